"""Offscreen rendering with reused :class:`mujoco.Renderer` instances.

Creating a renderer allocates a GL context and buffers (tens of milliseconds), so a
:class:`RenderPool` keeps one per image size and toggles depth and segmentation on
it. Rendering is headless (``MUJOCO_GL=egl`` unless set otherwise).
"""

from __future__ import annotations

import mujoco
import numpy as np
from numpy.typing import NDArray

__all__ = ("RenderPool",)


class RenderPool:
    """One renderer per image size for one model.

    Args:
        model: the compiled model (its ``vis.global_.offwidth/offheight`` bound the
            image size).
    """

    def __init__(self, model: mujoco.MjModel) -> None:
        self._model = model
        self._renderers: dict[tuple[int, int], mujoco.Renderer] = {}

    def renderer(self, width: int, height: int) -> mujoco.Renderer:
        """The renderer for ``width x height`` [px], created on first use."""
        key = (width, height)
        if key not in self._renderers:
            self._renderers[key] = mujoco.Renderer(self._model, height, width)
        return self._renderers[key]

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
