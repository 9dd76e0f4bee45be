"""Offscreen rendering with reused :class:`mujoco.Renderer` instances.

Creating a renderer allocates a GL context and buffers, so a :class:`RenderPool`
keeps one per image size and toggles depth and segmentation on it. Rendering is
headless (``MUJOCO_GL=egl`` unless set otherwise).

**One GL context per process.** On this project's CPU renderer (Mesa's llvmpipe)
the first MuJoCo render context in a new GL context costs about 0.25 s and its
first frame about 0.06 s more, against 0.07 and 0.02 s in a GL context that has
served a model before; a campaign worker builds a new model, and so a new
renderer, for every cell (scene and object). So every pool's renderers are
created in the process's one GL context (:func:`_shared_gl_context`, where the
backend has one), each with its own MuJoCo render context and offscreen buffer,
which is bound again before each render (a renderer created later in the same GL
context leaves its own bound). The images are the same bits as from renderers
with GL contexts of their own (``tests/world/test_render.py``).
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

__all__ = ("RenderPool",)


class _SharedGLContext:
    """Stands in for MuJoCo's GL context class: every instance is the one context.

    :class:`mujoco.Renderer` creates its GL context from
    ``mujoco.rendering.classic.gl_context.GLContext`` and frees it on close; while
    :func:`_shared_gl_context` is active it gets this instead, which makes the
    process's one context current and never frees it.
    """

    _context: Any = None  # the process's one GL context, made on first use
    _backend: Any = None  # the backend's own GL context class

    def __init__(self, width: int, height: int) -> None:
        if _SharedGLContext._context is None:
            _SharedGLContext._context = _SharedGLContext._backend(width, height)

    def make_current(self) -> None:
        _SharedGLContext._context.make_current()

    def as_current(self) -> Any:
        return _SharedGLContext._context.as_current()

    def free(self) -> None:
        """Kept for the process's other renderers (freed at exit)."""


@contextmanager
def _shared_gl_context() -> Iterator[bool]:
    """While active, a new :class:`mujoco.Renderer` uses the process's GL context.

    Yields:
        Whether the backend has a GL context class to share (else the renderer
        gets its own, as without this).
    """
    from mujoco.rendering.classic import gl_context

    backend = getattr(gl_context, "GLContext", None)
    if backend is None or backend is _SharedGLContext:
        yield backend is not None
        return
    _SharedGLContext._backend = backend
    gl_context.GLContext = _SharedGLContext
    try:
        yield True
    finally:
        gl_context.GLContext = backend


def _bind(renderer: mujoco.Renderer, shared: bool) -> None:
    """Make ``renderer``'s offscreen buffer the one drawn into and read from."""
    if shared:
        _SharedGLContext._context.make_current()
        mujoco.mjr_setBuffer(
            mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value,
            renderer._mjr_context,  # private: the renderer has no public one
        )


class RenderPool:
    """One renderer per image size for one model.

    Args:
        model: the compiled model (its ``vis.global_.offwidth/offheight`` bound the
            image size).
    """

    def __init__(self, model: mujoco.MjModel) -> None:
        self._model = model
        self._renderers: dict[tuple[int, int], mujoco.Renderer] = {}
        self._shared: dict[tuple[int, int], bool] = {}

    def renderer(self, width: int, height: int) -> mujoco.Renderer:
        """The renderer for ``width x height`` [px], created on first use.

        Its offscreen buffer is bound, ready to render into.
        """
        key = (width, height)
        if key not in self._renderers:
            with _shared_gl_context() as shared:
                self._renderers[key] = mujoco.Renderer(self._model, height, width)
            self._shared[key] = shared
        renderer = self._renderers[key]
        _bind(renderer, self._shared[key])
        return renderer

    def render(
        self,
        data: mujoco.MjData,
        camera: str | int,
        *,
        width: int,
        height: int,
        depth: bool = False,
        segmentation: bool = False,
    ) -> NDArray[np.generic]:
        """Render one image of ``data`` from ``camera``.

        Args:
            data: the state to draw (its kinematics must be current).
            camera: camera name or id.
            width: image width [px].
            height: image height [px].
            depth: return linear depth [m] instead of colour.
            segmentation: return (object id, object type) per pixel instead.

        Returns:
            ``uint8 (h, w, 3)`` colour, ``float32 (h, w)`` depth or ``int32
            (h, w, 2)`` segmentation.
        """
        r = self.renderer(width, height)
        r.update_scene(data, camera)
        if depth:
            r.enable_depth_rendering()
        elif segmentation:
            r.enable_segmentation_rendering()
        try:
            return np.asarray(r.render()).copy()
        finally:
            r.disable_depth_rendering()
            r.disable_segmentation_rendering()

    def render_rgbd(
        self, data: mujoco.MjData, camera: str | int, *, width: int, height: int
    ) -> tuple[NDArray[np.uint8], NDArray[np.float32]]:
        """Colour and depth of one scene update (two passes, one scene build).

        Returns:
            ``(rgb uint8 (h, w, 3), depth float32 (h, w) [m])``.
        """
        r = self.renderer(width, height)
        r.update_scene(data, camera)
        rgb = np.asarray(r.render()).copy()
        r.enable_depth_rendering()
        try:
            depth = np.asarray(r.render(), dtype=np.float32).copy()
        finally:
            r.disable_depth_rendering()
        return rgb, depth

    def close(self) -> None:
        """Free every renderer."""
        for r in self._renderers.values():
            r.close()
        self._renderers.clear()
        self._shared.clear()
