"""Oriented boxes fitted to an object's points on a horizontal support.

The footprint is the smallest-area rectangle around the points projected onto the
support plane (``cv2.minAreaRect``, rotating calipers); the box stands on the plane
and reaches the highest point. For an object whose top is seen whole (a box from
above) it is the object's own box; for rounded objects the hidden far side makes
the footprint shorter along the line of sight.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from world.perception.plane import Plane

__all__ = ("OrientedBox", "fit_oriented_box")


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class OrientedBox:
    """A box standing on a horizontal plane, yawed about the world's z axis.

    Attributes:
        center_world: centre of the box, (3,) [m].
        size_m: full extents (along its x, along its y, height), (3,) [m]; the x
            extent is the longer footprint side.
        yaw_rad: angle of the box's x axis from the world's x axis, in
            (-pi/2, pi/2] [rad] (a box is symmetric under a half turn).
    """

    center_world: NDArray[np.float64]
    size_m: NDArray[np.float64]
    yaw_rad: float

    def __post_init__(self) -> None:
        self.center_world.setflags(write=False)
        self.size_m.setflags(write=False)

    @property
    def extents_sorted_m(self) -> NDArray[np.float64]:
        """(longer footprint side, shorter footprint side, height) [m]."""
        return np.array([self.size_m[0], self.size_m[1], self.size_m[2]])


def fit_oriented_box(points_world: NDArray[np.float64], plane: Plane) -> OrientedBox:
    """Fit the standing box of an object's points.

    Args:
        points_world: the object's points, (n, 3) [m], n >= 1.
        plane: the (near-horizontal) plane the object stands on.

    Returns:
        The box: footprint by the minimum-area rectangle of the points' x-y
        coordinates, height from the plane to the highest point.
    """
    xy = np.ascontiguousarray(points_world[:, :2], dtype=np.float32)
    (cx, cy), (w, h), angle_deg = cv2.minAreaRect(xy)
    yaw = math.radians(angle_deg)
    if h > w:  # make x the longer side
        w, h = h, w
        yaw += 0.5 * math.pi
    yaw = math.atan2(math.sin(2.0 * yaw), math.cos(2.0 * yaw)) / 2.0  # (-pi/2, pi/2]
    if yaw <= -0.5 * math.pi:
        yaw += math.pi
    heights = plane.signed_distance(points_world)
    top = float(np.max(heights))
    base_z = plane.height_at(np.array([cx, cy]))
    center = np.array([float(cx), float(cy), base_z + 0.5 * top])
    return OrientedBox(
        center_world=center,
        size_m=np.array([float(w), float(h), top]),
        yaw_rad=float(yaw),
    )
