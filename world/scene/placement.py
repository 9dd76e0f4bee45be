"""Per-trial object placement: sampled from a seed in the table's placement region.

A room's other objects (``SceneSpec.objects``) are drawn after the trial's object,
each in its surface's region and clear of the objects already placed
(:func:`sample_room_placements`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from world.scene.compose import RoomObject
from world.scene.objects import ObjectSpec
from world.scene.spec import SceneSpec

__all__ = (
    "ObjectPlacement",
    "RoomPlacement",
    "placement_pose",
    "sample_placement",
    "sample_room_placements",
)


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


@dataclass(frozen=True, slots=True, kw_only=True)
class RoomPlacement:
    """Where one of a room's other objects stands, in its surface's frame.

    Attributes:
        body: the object's body.
        on: the surface's name.
        x_from_near_edge_m, y_m, yaw_rad: as :class:`ObjectPlacement`.
        position_world_m: the body's position at release, (3,) [m].
    """

    body: str
    on: str
    x_from_near_edge_m: float
    y_m: float
    yaw_rad: float
    position_world_m: tuple[float, float, float]


def sample_room_placements(
    rng: np.random.Generator,
    scene: SceneSpec,
    objects: tuple[RoomObject, ...],
    taken: list[tuple[float, float, float]],
    *,
    gap_m: float = 0.03,
    max_attempts: int = 100,
) -> tuple[RoomPlacement, ...] | None:
    """Draw a pose for each of a room's other objects, clear of each other.

    The free-space check: two objects' footprint circles (``RoomObject.radius_m``)
    stay ``gap_m`` apart, and apart from the circles in ``taken``.

    Args:
        rng: the trial's generator (three draws per attempt).
        scene: the surfaces.
        objects: the room's other objects, in order.
        taken: ``(x, y, radius)`` circles already on surfaces (the trial's
            object); extended with each placed object.
        gap_m: clearance between footprints [m].
        max_attempts: draws per object.

    Returns:
        The placements, or ``None`` when one object found no free pose.
    """
    surfaces = scene.surfaces()
    out = []
    for obj in objects:
        surface = surfaces[obj.entry.on]
        for _ in range(max_attempts):
            x = float(rng.uniform(*obj.entry.x_from_near_edge_m))
            y = float(rng.uniform(*obj.entry.y_m))
            yaw = math.radians(float(rng.uniform(*obj.spec.placement.yaw_deg)))
            local = np.array([-0.5 * surface.size_m[0] + x, y, 0.0, 1.0])
            local[2] = -obj.bottom_m + scene.placement.drop_height_m
            world_pos = (surface.T_world_surface @ local)[:3]
            clear = all(
                math.hypot(world_pos[0] - cx, world_pos[1] - cy)
                >= obj.radius_m + r + gap_m
                for cx, cy, r in taken
            )
            if clear:
                break
        else:
            return None
        taken.append((float(world_pos[0]), float(world_pos[1]), obj.radius_m))
        surface_yaw = math.atan2(
            surface.T_world_surface[1, 0], surface.T_world_surface[0, 0]
        )
        out.append(
            RoomPlacement(
                body=obj.body,
                on=surface.name,
                x_from_near_edge_m=x,
                y_m=y,
                yaw_rad=surface_yaw + yaw,
                position_world_m=(
                    float(world_pos[0]),
                    float(world_pos[1]),
                    float(world_pos[2]),
                ),
            )
        )
    return tuple(out)
