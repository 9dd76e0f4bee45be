"""RenderPool: renderers of several models in the process's one GL context."""

from __future__ import annotations

import mujoco
import numpy as np

from world import Sim
from world import render as render_module

CAMERA = "head_rgbd_sensor"
WIDTH, HEIGHT = 320, 240


def _own_context_images(sim: Sim) -> tuple[np.ndarray, np.ndarray]:
    """Colour and depth from a plain renderer with a GL context of its own."""
    with mujoco.Renderer(sim.model, HEIGHT, WIDTH) as renderer:
        renderer.update_scene(sim.data, CAMERA)
        rgb = renderer.render().copy()
        renderer.enable_depth_rendering()
        depth = renderer.render().copy()
    return rgb, depth


def test_pools_sharing_one_gl_context_render_what_own_contexts_do() -> None:
    # Three models (two scenes, three objects), rendered in turn twice: each
    # pool's renderer draws into its own buffer, whichever rendered last.
    sims = [
        Sim.load("dining_table", "mug"),
        Sim.load("coffee_table", "salt_box"),
        Sim.load("dining_table", "cup"),
    ]
    for k, sim in enumerate(sims):
        sim.reset(k + 1)
    expected = [_own_context_images(sim) for sim in sims]
    for _ in range(2):
        for sim, (rgb, depth) in zip(sims, expected, strict=True):
            got_rgb, got_depth = sim.renderers.render_rgbd(
                sim.data, CAMERA, width=WIDTH, height=HEIGHT
            )
            assert np.array_equal(got_rgb, rgb)
            assert np.array_equal(got_depth, depth)
            colour = sim.renderers.render(sim.data, CAMERA, width=WIDTH, height=HEIGHT)
            assert np.array_equal(colour, rgb)
    # The images differ between the scenes (the comparison is not of blank ones).
    assert not np.array_equal(expected[0][0], expected[1][0])
    assert float(np.std(expected[0][1])) > 0.01
    # And the pools did share the one context.
    assert render_module._SharedGLContext._context is not None
    for sim in sims:
        sim.close()
    # A pool made after others were closed still renders what a plain one does.
    again = Sim.load("coffee_table", "salt_box")
    again.reset(2)
    rgb, depth = again.renderers.render_rgbd(
        again.data, CAMERA, width=WIDTH, height=HEIGHT
    )
    assert np.array_equal(rgb, expected[1][0])
    assert np.array_equal(depth, expected[1][1])
