"""Per-trial object placement: sampled from a seed in the table's placement region."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from world.scene.objects import ObjectSpec
from world.scene.spec import SceneSpec

__all__ = ("ObjectPlacement", "placement_pose", "sample_placement")


@dataclass(frozen=True, slots=True, kw_only=True)
class ObjectPlacement:
    """Where an object stands on the table, in the table frame.

    Attributes:
        x_from_near_edge_m: depth from the table edge facing the robot [m].
        y_m: lateral position (table y) [m].
        yaw_rad: yaw of the object's x axis from the table's x axis [rad].
    """

    x_from_near_edge_m: float
    y_m: float
    yaw_rad: float


def sample_placement(
    rng: np.random.Generator, scene: SceneSpec, obj: ObjectSpec
) -> ObjectPlacement:
    """Draw one placement uniformly from the scene's region and the object's yaws.

    Args:
        rng: the trial's generator (three draws: depth, lateral, yaw).
        scene: gives the region.
        obj: gives the yaw range.

    Returns:
        The placement (not yet checked for interpenetration).
    """
    region = scene.placement
    x = float(rng.uniform(*region.x_from_near_edge_m))
    y = float(rng.uniform(*region.y_m))
    yaw = math.radians(float(rng.uniform(*obj.placement.yaw_deg)))
    return ObjectPlacement(x_from_near_edge_m=x, y_m=y, yaw_rad=yaw)


def placement_pose(
    placement: ObjectPlacement,
    scene: SceneSpec,
    T_world_table: NDArray[np.float64],
    object_bottom_m: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """World position and quaternion of the object's body for a placement.

    Args:
        placement: the placement in the table frame.
        scene: gives the table depth and the release height.
        T_world_table: table frame pose (4, 4).
        object_bottom_m: lowest point of the object in its frame [m] (<= 0).

    Returns:
        ``(pos (3,), quat (4,) w x y z)``; the object is released
        ``placement.drop_height_m`` above the top.
    """
    x_table = -0.5 * scene.table.top_size_m[0] + placement.x_from_near_edge_m
    z = -object_bottom_m + scene.placement.drop_height_m
    pos = (T_world_table @ np.array([x_table, placement.y_m, z, 1.0]))[:3]
    yaw_table = math.atan2(T_world_table[1, 0], T_world_table[0, 0])
    yaw = yaw_table + placement.yaw_rad
    quat = np.array([math.cos(0.5 * yaw), 0.0, 0.0, math.sin(0.5 * yaw)])
    return pos, quat
