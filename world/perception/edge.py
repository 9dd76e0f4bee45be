"""The near edge of the supporting surface, seen from the robot's base.

Alignment must not drive the base into the table. The head camera sees the table
top as a plane; its near edge is where the plane's points begin, seen along the
base's forward axis. Only sensor data are used: the frame, the fitted plane and
the robot's odometry.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from world.perception.cloud import point_cloud
from world.perception.plane import Plane
from world.robot.readings import RGBDFrame

__all__ = ("near_edge_distance_m",)

#: Points within this of the plane belong to the surface [m].
_BAND_M = 0.01
#: Only points this close to the base's forward axis count [m]: the edge in
#: front of the robot, not a far corner of the table.
_CORRIDOR_M = 0.35
#: The edge is this percentile of the surface points' distances ahead; a low
#: percentile ignores a few stray points, not the edge itself.
_PERCENTILE = 1.0
#: Fewer surface points than this in the corridor: no edge estimate.
_MIN_POINTS = 50


def near_edge_distance_m(
    frame: RGBDFrame,
    plane: Plane,
    T_world_base: NDArray[np.float64],
    *,
    stride: int = 4,
) -> float | None:
    """Distance from the base origin to the surface's near edge along base x.

    Args:
        frame: a head RGB-D frame that sees the surface.
        plane: the supporting plane fitted in that frame.
        T_world_base: the base pose from odometry, (4, 4).
        stride: pixel grid step [px].

    Returns:
        The distance [m], or ``None`` when it cannot be seen: too little of the
        surface ahead in view, or the surface running off the bottom of the image
        (the edge is then nearer than anything in view).
    """
    cloud = point_cloud(frame, stride=stride)
    distance = np.full(cloud.valid.shape, np.inf)
    distance[cloud.valid] = np.abs(
        plane.signed_distance(cloud.points_world[cloud.valid])
    )
    on_plane = distance < _BAND_M
    if np.count_nonzero(on_plane) < _MIN_POINTS or on_plane[-1].any():
        return None
    T_base_world = np.linalg.inv(T_world_base)
    points = cloud.points_world[on_plane]
    in_base = points @ T_base_world[:3, :3].T + T_base_world[:3, 3]
    ahead = in_base[(np.abs(in_base[:, 1]) < _CORRIDOR_M) & (in_base[:, 0] > 0.0)]
    if len(ahead) < _MIN_POINTS:
        return None
    return float(np.percentile(ahead[:, 0], _PERCENTILE))
