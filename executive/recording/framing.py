"""Where the recording's 3-D view looks first: the workspace, the table and the robot.

The scene file's overview camera (``overview_camera:`` with ``pos_m`` and
``target_m``) is already chosen to show the robot at the table; the 3-D view starts
from the same direction, a little closer, because the view pane is small and the
robot and table should fill it.
"""

from __future__ import annotations

import numpy as np

from executive.recording.blueprint import Framing
from world import Sim

__all__ = ("workspace_framing",)

#: The eye's distance to the target, as a fraction of the overview camera's [1].
_DISTANCE = 0.8


def workspace_framing(sim: Sim) -> Framing:
    """Frame the 3-D view on the scene's workspace, from its overview camera.

    Args:
        sim: the simulation (its scene spec gives the overview camera).

    Returns:
        The eye and its target in the world frame [m].
    """
    camera = sim.scene.scene.overview_camera
    target = np.asarray(camera.target_m, dtype=np.float64)
    eye = target + _DISTANCE * (np.asarray(camera.pos_m, dtype=np.float64) - target)
    return Framing(
        eye_m=(float(eye[0]), float(eye[1]), float(eye[2])),
        target_m=(float(target[0]), float(target[1]), float(target[2])),
    )
