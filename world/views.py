"""Pictures of a trial for people: the overview camera and the head camera."""

from __future__ import annotations

import cv2
import numpy as np
from numpy.typing import NDArray

from world.robot.names import CAMERA_NAME
from world.sim import Sim

__all__ = ("trial_views",)


def trial_views(sim: Sim, *, width: int = 640, height: int = 480) -> NDArray[np.uint8]:
    """The scene's overview camera and the head camera, side by side, labelled.

    Args:
        sim: the Sim to draw (its current state).
        width: width of each view [px].
        height: height of each view [px].

    Returns:
        RGB image ``uint8 (height, 2 * width, 3)``.
    """
    overview = sim.render(sim.scene.overview_camera, width=width, height=height)
    head = sim.render(CAMERA_NAME, width=width, height=height)
    panels = []
    for image, label in ((overview, "overview"), (head, "head_rgbd_sensor")):
        panel = np.ascontiguousarray(image, dtype=np.uint8)
        cv2.putText(
            panel,
            label,
            (10, 24),
            cv2.FONT_HERSHEY_SIMPLEX,
            0.6,
            (255, 255, 255),
            2,
            cv2.LINE_AA,
        )
        panels.append(panel)
    caption = f"{sim.scene.scene.name} / {sim.scene.obj.name} / t={sim.time_s:.2f}s"
    info = sim.last_reset
    if info is not None:
        caption += f" / seed {info.seed}"
    cv2.putText(
        panels[0],
        caption,
        (10, height - 12),
        cv2.FONT_HERSHEY_SIMPLEX,
        0.5,
        (255, 255, 255),
        1,
        cv2.LINE_AA,
    )
    return np.hstack(panels)
