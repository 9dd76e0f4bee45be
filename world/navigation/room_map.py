"""``RoomMap``: the map of a room the robot is given, and its named places.

A domestic robot is set up in its home once: a map of the floor with the
furniture on it and the places it is sent to ("the coffee table", "the
counter"), as RoboCup@Home and the WRS give their teams. :func:`room_map` makes
that map from a scene file: the footprint of every piece of furniture (the
table's, the furniture's, the walls as the map's bounds), never the objects,
which the robot finds with its camera. What the map does not hold (a chair
pushed out, an object dropped on the floor) the base laser sees: ``move_to``
adds its returns to the map before it plans and watches them while it drives.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

from world.navigation.grid import Footprint, OccupancyGrid
from world.scene.spec import PlaceSpec, SceneSpec

__all__ = ("RoomMap", "room_map")

#: The map's cell size [m].
MAP_RESOLUTION_M = 0.05


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class RoomMap:
    """The robot's map of its room.

    Attributes:
        name: the scene's name.
        grid: the floor, furniture occupied, outside the walls occupied.
        footprints: the furniture's footprints (the table first).
        places: named base poses: ``start``, one per surface (in front of its
            near edge, facing it), the scene's own ``places``.
    """

    name: str
    grid: OccupancyGrid
    footprints: tuple[Footprint, ...]
    places: Mapping[str, PlaceSpec]


def room_map(scene: SceneSpec, resolution_m: float = MAP_RESOLUTION_M) -> RoomMap:
    """The map of a scene's room (walls as its bounds; without walls, the floor's).

    Args:
        scene: the scene.
        resolution_m: cell size [m].

    Returns:
        The map.
    """
    t = scene.table
    footprints = [
        Footprint(
            center_xy_m=t.center_xy_m,
            size_m=t.top_size_m,
            yaw_rad=math.radians(t.yaw_deg),
            name=t.name,
        )
    ]
    for f in scene.furniture:
        footprints.append(
            Footprint(
                center_xy_m=f.center_xy_m,
                size_m=(f.size_m[0], f.size_m[1]),
                yaw_rad=math.radians(f.yaw_deg),
                name=f.name,
            )
        )
    if scene.walls is not None:
        (cx, cy), (sx, sy) = scene.walls.center_xy_m, scene.walls.size_m
    else:
        (cx, cy), (sx, sy) = (
            (0.0, 0.0),
            (2 * scene.floor_size_m[0], 2 * scene.floor_size_m[1]),
        )
    bounds = ((cx - 0.5 * sx, cy - 0.5 * sy), (cx + 0.5 * sx, cy + 0.5 * sy))
    grid = OccupancyGrid.from_footprints(footprints, bounds, resolution_m)
    return RoomMap(
        name=scene.name,
        grid=grid,
        footprints=tuple(footprints),
        places=MappingProxyType(scene.all_places()),
    )
