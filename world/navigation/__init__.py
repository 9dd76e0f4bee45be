"""Planning the base's paths in a room.

``grid`` (:class:`OccupancyGrid`: the floor as a grid in the world frame, built from
furniture :class:`Footprint` s and the room's walls, with laser returns added, and
each cell's clearance), ``room_map`` (:class:`RoomMap`: the map of a room the
robot is given, from the scene's furniture, with its named places), ``planner``
(:func:`plan_path`: a shortest safe path for the base disc, searched by
``scipy.sparse.csgraph.dijkstra`` with a cost for coming near furniture and
shortened by line-of-sight shortcuts; a :class:`PathPlan`, or a :class:`NoPath`
with its reason).

Typical use::

    from world.navigation import Footprint, OccupancyGrid, PathPlan, plan_path

    table = Footprint(center_xy_m=(2.5, 3.0), size_m=(1.2, 0.8), name="table")
    grid = OccupancyGrid.from_footprints([table], ((0.0, 0.0), (5.0, 6.0)), 0.05)
    outcome = plan_path(grid, (1.0, 1.0), (4.0, 5.0))
    if isinstance(outcome, PathPlan):
        print(outcome.waypoints_xy, outcome.length_m)

Positions are in the world (odometry) frame's x-y plane [m]; grid arrays are
indexed ``[ix, iy]`` (ix along world x).
"""

from __future__ import annotations

from world.navigation.grid import Bounds, Footprint, OccupancyGrid
from world.navigation.planner import (
    HSR_BASE_RADIUS_M,
    NoPath,
    NoPathReason,
    PathPlan,
    PlannerParams,
    PlanOutcome,
    nearest_free,
    plan_path,
)
from world.navigation.room_map import RoomMap, room_map

__all__ = (
    "HSR_BASE_RADIUS_M",
    "Bounds",
    "Footprint",
    "NoPath",
    "NoPathReason",
    "OccupancyGrid",
    "PathPlan",
    "PlanOutcome",
    "PlannerParams",
    "RoomMap",
    "nearest_free",
    "plan_path",
    "room_map",
)
