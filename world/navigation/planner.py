"""Base paths in a room: a shortest safe way for the (disc-shaped) HSR base.

The base is a disc (radius :data:`HSR_BASE_RADIUS_M`) on a holonomic base, so a
path only needs positions. On an :class:`~world.navigation.grid.OccupancyGrid`:

1. Cells whose clearance is below the robot's radius are forbidden (the disc
   would overlap furniture or a wall there).
2. The other cells form an 8-connected graph (a diagonal step only where both
   cells beside it are allowed too, so no step cuts a forbidden corner). A step
   costs its length times ``1 + w * max(0, (c_pref - c) / c_pref)`` (``c`` the
   clearance of the cells it joins, averaged over its two ends), so the path keeps
   away from furniture where there is room to.
3. The search itself is :func:`scipy.sparse.csgraph.dijkstra`: a well-kept, tested
   library does the search; this module only builds the graph (vectorised with
   numpy, no Python loop over cells) and reads the path back. A planning library
   of its own was not taken: OMPL's sampling planners answer high-dimensional
   problems (its Python wheels carry a large C++ build) and give no shortest path
   on a 2-D map; the small grid A* packages on PyPI (``pathfinding`` and the like)
   are pure Python, slower than scipy's compiled search on 40 000 cells, and would
   be one more dependency for what scipy, already one, does.
4. The cell path is shortened by line-of-sight shortcuts: a straight segment
   replaces a stretch of it when every cell the segment touches has a clearance of
   at least ``min(robot_radius_m + margin_m, least clearance along the stretch)``.
   The shortened path is therefore never closer to furniture than the searched one
   where that was closer than ``robot_radius_m + margin_m``, and never closer than
   ``robot_radius_m + margin_m`` elsewhere: a path found stays valid.

The waypoints are in the world frame, from the exact start to the exact goal. A
path that cannot be found is a :class:`NoPath` outcome with its reason, not an
exception.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from common import SPEC_CONFIG
from world.navigation.grid import OccupancyGrid

__all__ = (
    "HSR_BASE_RADIUS_M",
    "NoPath",
    "NoPathReason",
    "PathPlan",
    "PlanOutcome",
    "PlannerParams",
    "nearest_free",
    "plan_path",
)

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Radius of the HSR's base disc (``base_disc`` in the robot model) [m].
HSR_BASE_RADIUS_M = 0.2186

#: Why no path was found.
NoPathReason = Literal["start_blocked", "goal_blocked", "no_path"]

#: The 8-connected steps, one of each opposite pair (the graph is undirected).
_STEPS = ((1, 0), (0, 1), (1, 1), (1, -1))


@dataclass(frozen=True, slots=True, kw_only=True)
class PlannerParams:
    """Parameters of :func:`plan_path`.

    Attributes:
        preferred_clearance_m: clearance (base centre to furniture) below which a
            step costs more [m]; set it above the robot's radius.
        clearance_weight: how much more a step at zero clearance costs, relative
            to its length (0 makes the search a plain shortest path) [-].
        shortcut: shorten the searched cell path by line-of-sight shortcuts;
            ``False`` returns the cell centres the search went through.
    """

    __pydantic_config__ = SPEC_CONFIG
    preferred_clearance_m: float = 0.5
    clearance_weight: float = 2.0
    shortcut: bool = True

    def __post_init__(self) -> None:
        """Validate ranges."""
        if not (
            math.isfinite(self.preferred_clearance_m)
            and self.preferred_clearance_m > 0.0
        ):
            raise ValueError(
                f"preferred_clearance_m must be a positive number, got "
                f"{self.preferred_clearance_m}"
            )
        if not (math.isfinite(self.clearance_weight) and self.clearance_weight >= 0.0):
            raise ValueError(
                f"clearance_weight must be a number >= 0, got {self.clearance_weight}"
            )


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class PathPlan:
    """A path found.

    Attributes:
        waypoints_xy: the path's corners in the world frame, (n, 2) [m], n >= 2,
            from the exact start to the exact goal; the base goes straight between
            consecutive ones.
        length_m: the path's length [m].
        min_clearance_m: the least clearance of the grid cells the path touches
            (base centre to the nearest occupied cell) [m]; at least the robot's
            radius.
    """

    waypoints_xy: FloatArray
    length_m: float
    min_clearance_m: float

    def __post_init__(self) -> None:
        """Validate the shape; store a read-only copy."""
        waypoints = np.array(self.waypoints_xy, dtype=np.float64)
        if waypoints.ndim != 2 or waypoints.shape[1] != 2 or len(waypoints) < 2:
            raise ValueError(
                f"waypoints_xy must be (n, 2) with n >= 2, got {waypoints.shape}"
            )
        waypoints.setflags(write=False)
        object.__setattr__(self, "waypoints_xy", waypoints)


@dataclass(frozen=True, slots=True, kw_only=True)
class NoPath:
    """No path was found.

    Attributes:
        reason: ``"start_blocked"`` (the robot does not fit at the start),
            ``"goal_blocked"`` (nor at the goal) or ``"no_path"`` (no way joins
            them).
        message: the measured facts, one sentence.
    """

    reason: NoPathReason
    message: str

    def __post_init__(self) -> None:
        """Validate the reason."""
        if self.reason not in get_args(NoPathReason):
            raise ValueError(
                f"reason must be one of {get_args(NoPathReason)}, got {self.reason!r}"
            )


#: What :func:`plan_path` returns.
PlanOutcome = PathPlan | NoPath


def plan_path(
    grid: OccupancyGrid,
    start_xy: ArrayLike,
    goal_xy: ArrayLike,
    *,
    robot_radius_m: float = HSR_BASE_RADIUS_M,
    margin_m: float = 0.05,
    params: PlannerParams | None = None,
) -> PlanOutcome:
    """Plan the base's path from a start to a goal position (see the module).

    Args:
        grid: the room's map.
        start_xy: the base's position now in the world frame, (2,) [m].
        goal_xy: where the base should go, (2,) [m].
        robot_radius_m: the base disc's radius [m]; cells closer to furniture are
            forbidden. Clearance is measured between cell centres: to keep the
            true disc off the furniture for certain, add ``sqrt(2)`` cells.
        margin_m: clearance beyond the radius that shortcuts keep where the searched
            path had it [m].
        params: the search's costs; ``None`` uses the defaults.

    Returns:
        A :class:`PathPlan`, or a :class:`NoPath` with its reason.

    Raises:
        ValueError: a point is not 2 finite numbers, the radius is not positive or
            the margin is negative.
    """
    params = PlannerParams() if params is None else params
    start = _point(start_xy, "start_xy")
    goal = _point(goal_xy, "goal_xy")
    if not (math.isfinite(robot_radius_m) and robot_radius_m > 0.0):
        raise ValueError(f"robot_radius_m must be positive, got {robot_radius_m}")
    if not (math.isfinite(margin_m) and margin_m >= 0.0):
        raise ValueError(f"margin_m must be a number >= 0, got {margin_m}")

    clearance = grid.clearance_m()
    allowed = (clearance >= robot_radius_m) & ~grid.occupied
    ends: tuple[tuple[FloatArray, NoPathReason, str], ...] = (
        (start, "start_blocked", "start"),
        (goal, "goal_blocked", "goal"),
    )
    for point, reason, what in ends:
        problem = _blocked(grid, allowed, point, robot_radius_m, what)
        if problem is not None:
            return NoPath(reason=reason, message=problem)

    ny = grid.shape[1]
    start_cell = grid.cell_of(start)
    goal_cell = grid.cell_of(goal)
    start_node = start_cell[0] * ny + start_cell[1]
    goal_node = goal_cell[0] * ny + goal_cell[1]
    graph = _graph(grid, allowed, params)
    distances, predecessors = dijkstra(
        graph, directed=False, indices=start_node, return_predecessors=True
    )
    if not math.isfinite(distances[goal_node]):
        reached = int(np.count_nonzero(np.isfinite(distances)))
        return NoPath(
            reason="no_path",
            message=(
                f"no way fits a robot of radius {robot_radius_m:.3f} m from "
                f"({start[0]:.2f}, {start[1]:.2f}) m to ({goal[0]:.2f}, "
                f"{goal[1]:.2f}) m: the {reached} cells "
                f"({reached * grid.resolution_m**2:.2f} m^2) reachable from the "
                "start do not include the goal"
            ),
        )

    nodes = [goal_node]
    while nodes[-1] != start_node:
        nodes.append(int(predecessors[nodes[-1]]))
    path_nodes = np.array(nodes[::-1], dtype=np.int64)
    cells = np.stack((path_nodes // ny, path_nodes % ny), axis=1)
    centres = grid.origin_xy_m + (cells + 0.5) * grid.resolution_m
    if len(cells) == 1:  # start and goal in one cell
        points = np.vstack((start, goal))
        point_clearance = np.full(2, clearance[start_cell])
    else:  # the exact ends in place of their cells' centres
        points = np.vstack((start, centres[1:-1], goal))
        point_clearance = clearance[cells[:, 0], cells[:, 1]]
    if params.shortcut:
        keep = _shortcut(grid, points, point_clearance, robot_radius_m + margin_m)
        points = points[keep]
    segment_clearance = [
        grid.segment_clearance_m(a, b) for a, b in itertools.pairwise(points)
    ]
    length = float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))
    return PathPlan(
        waypoints_xy=points,
        length_m=length,
        min_clearance_m=float(min(segment_clearance)),
    )


def nearest_free(
    grid: OccupancyGrid, xy: ArrayLike, radius_m: float
) -> FloatArray | None:
    """The nearest cell centre where a disc of some radius fits.

    Use it to move a start or goal that :func:`plan_path` reports blocked.

    Args:
        grid: the room's map.
        xy: a point in the world frame, (2,) [m].
        radius_m: the disc's radius [m].

    Returns:
        The centre (2,) [m] of the nearest free cell whose clearance is at least
        ``radius_m`` (ties go to the lowest ``(ix, iy)``), or ``None`` if there is
        none.
    """
    point = _point(xy, "xy")
    free = (grid.clearance_m() >= radius_m) & ~grid.occupied
    cells = np.argwhere(free)
    if len(cells) == 0:
        return None
    centres = grid.origin_xy_m + (cells + 0.5) * grid.resolution_m
    best = int(np.argmin(np.sum((centres - point) ** 2, axis=1)))
    return np.asarray(centres[best], dtype=np.float64)


def _point(xy: ArrayLike, what: str) -> FloatArray:
    """A finite point (2,) [m], or ValueError."""
    point = np.asarray(xy, dtype=np.float64).reshape(-1)
    if point.shape != (2,) or not np.all(np.isfinite(point)):
        raise ValueError(f"{what} must be 2 finite numbers, got {point}")
    return point


def _blocked(
    grid: OccupancyGrid,
    allowed: NDArray[np.bool_],
    point: FloatArray,
    robot_radius_m: float,
    what: str,
) -> str | None:
    """Why the robot does not fit at a point, or ``None`` when it does."""
    cell = grid.cell_of(point)
    where = f"the {what} ({point[0]:.2f}, {point[1]:.2f}) m"
    if not grid.contains(cell):
        (x0, y0), res = grid.origin_xy_m, grid.resolution_m
        nx, ny = grid.shape
        return (
            f"{where} is outside the map (x in [{x0:.2f}, {x0 + nx * res:.2f}] m, "
            f"y in [{y0:.2f}, {y0 + ny * res:.2f}] m)"
        )
    if not allowed[cell]:
        return (
            f"{where} is {grid.clearance_m()[cell]:.3f} m from the nearest "
            f"obstacle, less than the robot radius {robot_radius_m:.3f} m"
        )
    return None


def _graph(
    grid: OccupancyGrid, allowed: NDArray[np.bool_], params: PlannerParams
) -> coo_matrix:
    """The allowed cells' 8-connected graph; node ``ix * ny + iy``, cost per step."""
    nx, ny = grid.shape
    clearance = grid.clearance_m()
    penalty = params.clearance_weight * np.clip(
        (params.preferred_clearance_m - clearance) / params.preferred_clearance_m,
        0.0,
        None,
    )
    index = np.arange(nx * ny, dtype=np.int64).reshape(nx, ny)
    rows: list[IntArray] = []
    cols: list[IntArray] = []
    weights: list[FloatArray] = []
    for dx, dy in _STEPS:
        # The cells a step of (dx, dy) leaves from, as slices of the grid.
        src_x = slice(0, nx - dx)
        dst_x = slice(dx, nx)
        src_y = slice(0, ny - dy) if dy >= 0 else slice(-dy, ny)
        dst_y = slice(dy, ny) if dy >= 0 else slice(0, ny + dy)
        ok = allowed[src_x, src_y] & allowed[dst_x, dst_y]
        if dx != 0 and dy != 0:
            # No corner cutting: both cells beside a diagonal step are allowed.
            ok &= allowed[dst_x, src_y] & allowed[src_x, dst_y]
        step_m = grid.resolution_m * math.hypot(dx, dy)
        cost = step_m * (
            1.0 + 0.5 * (penalty[src_x, src_y][ok] + penalty[dst_x, dst_y][ok])
        )
        rows.append(index[src_x, src_y][ok])
        cols.append(index[dst_x, dst_y][ok])
        weights.append(cost)
    return coo_matrix(
        (np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))),
        shape=(nx * ny, nx * ny),
    ).tocsr()


def _shortcut(
    grid: OccupancyGrid,
    points: FloatArray,
    point_clearance: FloatArray,
    wanted_m: float,
) -> IntArray:
    """Which points (indices, first and last kept) of a path remain after shortcuts.

    From each kept point, the path goes straight to the farthest following point
    before the first one a straight segment cannot reach: one whose cells all have
    at least ``min(wanted_m, least point clearance of the stretch it replaces)``.
    """
    keep = [0]
    anchor = 0
    n = len(points)
    while anchor < n - 1:
        best = anchor + 1
        least = min(point_clearance[anchor], point_clearance[best])
        for j in range(anchor + 2, n):
            least = min(least, point_clearance[j])
            needed = min(wanted_m, least)
            if grid.segment_clearance_m(points[anchor], points[j]) < needed:
                break
            best = j
        keep.append(best)
        anchor = best
    return np.array(keep, dtype=np.int64)
