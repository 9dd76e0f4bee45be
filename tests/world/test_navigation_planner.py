"""Base path planning on the occupancy grid (no simulation)."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from numpy.typing import NDArray

from common import ConfigError, parse_spec
from world.navigation import (
    HSR_BASE_RADIUS_M,
    Footprint,
    NoPath,
    OccupancyGrid,
    PathPlan,
    PlannerParams,
    PlanOutcome,
    nearest_free,
    plan_path,
)

RES = 0.05
ROOM = ((0.0, 0.0), (5.0, 6.0))
RADIUS = HSR_BASE_RADIUS_M
TABLE = Footprint(center_xy_m=(2.5, 3.0), size_m=(1.2, 0.8), name="table")
SOFA = Footprint(center_xy_m=(1.0, 5.2), size_m=(2.0, 0.9), yaw_rad=0.2, name="sofa")


def _plan(outcome: PlanOutcome) -> PathPlan:
    assert isinstance(outcome, PathPlan), outcome
    return outcome


def _samples(plan: PathPlan, step_m: float = 0.005) -> NDArray[np.float64]:
    """Points every ``step_m`` along every segment, ends included."""
    points = [plan.waypoints_xy[:1]]
    for a, b in zip(plan.waypoints_xy[:-1], plan.waypoints_xy[1:], strict=True):
        n = max(2, math.ceil(float(np.linalg.norm(b - a)) / step_m) + 1)
        t = np.linspace(0.0, 1.0, n)[:, None]
        points.append(a + t * (b - a))
    return np.vstack(points)


def _assert_valid(
    grid: OccupancyGrid,
    plan: PathPlan,
    start: tuple[float, float],
    goal: tuple[float, float],
) -> NDArray[np.float64]:
    """The plan joins start and goal, keeps the radius everywhere; its samples."""
    np.testing.assert_array_equal(plan.waypoints_xy[0], start)
    np.testing.assert_array_equal(plan.waypoints_xy[-1], goal)
    samples = _samples(plan)
    clearance = grid.clearance_at(samples)
    assert grid.clearance_at(plan.waypoints_xy).min() >= RADIUS
    assert clearance.min() >= RADIUS, samples[np.argmin(clearance)]
    assert plan.min_clearance_m >= RADIUS
    # The reported clearance is exact on the grid: no sample is closer.
    assert plan.min_clearance_m <= clearance.min() + 1e-12
    steps = np.linalg.norm(np.diff(plan.waypoints_xy, axis=0), axis=1)
    assert plan.length_m == pytest.approx(float(steps.sum()))
    return samples


def _distance_to(points: NDArray[np.float64], fp: Footprint) -> NDArray[np.float64]:
    """Exact distance of points (n, 2) to a filled oriented rectangle."""
    c, s = math.cos(fp.yaw_rad), math.sin(fp.yaw_rad)
    d = points - np.asarray(fp.center_xy_m)
    along = np.abs(d[:, 0] * c + d[:, 1] * s) - 0.5 * fp.size_m[0]
    across = np.abs(-d[:, 0] * s + d[:, 1] * c) - 0.5 * fp.size_m[1]
    return np.asarray(np.hypot(np.maximum(along, 0.0), np.maximum(across, 0.0)))


def _wall_with_gap(gap_center_y_m: float, gap_m: float) -> list[Footprint]:
    """A 0.1 m thick wall across the room at x = 2.5, with one gap."""
    low = gap_center_y_m - 0.5 * gap_m
    high = gap_center_y_m + 0.5 * gap_m
    return [
        Footprint(center_xy_m=(2.5, 0.5 * low), size_m=(0.1, low), name="wall"),
        Footprint(
            center_xy_m=(2.5, 0.5 * (high + 6.0)), size_m=(0.1, 6.0 - high), name="wall"
        ),
    ]


def _crossing_y(plan: PathPlan, x_m: float) -> float:
    """Where the path first crosses the line x = x_m."""
    for a, b in zip(plan.waypoints_xy[:-1], plan.waypoints_xy[1:], strict=True):
        if (a[0] - x_m) * (b[0] - x_m) <= 0.0 and a[0] != b[0]:
            t = (x_m - a[0]) / (b[0] - a[0])
            return float(a[1] + t * (b[1] - a[1]))
    raise AssertionError("the path does not cross the line")


def test_empty_room_path_is_the_straight_line() -> None:
    grid = OccupancyGrid.from_footprints([], ROOM, RES)
    start, goal = (0.7, 0.9), (4.2, 5.1)
    plan = _plan(plan_path(grid, start, goal))
    _assert_valid(grid, plan, start, goal)
    straight = math.dist(start, goal)
    assert plan.length_m == pytest.approx(straight, rel=0.01)
    assert len(plan.waypoints_xy) == 2
    # Without shortcuts, the cells the search went through: one per step, at
    # most 8 % longer than the line on the 8-connected grid.
    cells = _plan(plan_path(grid, start, goal, params=PlannerParams(shortcut=False)))
    _assert_valid(grid, cells, start, goal)
    assert len(cells.waypoints_xy) > 50
    assert straight < cells.length_m < 1.09 * straight


def test_path_goes_around_a_table_in_the_middle() -> None:
    grid = OccupancyGrid.from_footprints([TABLE, SOFA], ROOM, RES)
    start, goal = (2.5, 1.0), (2.6, 4.9)
    plan = _plan(plan_path(grid, start, goal))
    samples = _assert_valid(grid, plan, start, goal)
    # The table (0.8 m deep) stands in the straight line: the way around is
    # longer, but not by more than going round the table's corner.
    straight = math.dist(start, goal)
    assert plan.length_m > straight + 0.3
    assert plan.length_m < straight + 1.5
    # In true geometry, the base disc keeps off the table to within the grid's
    # error (sqrt(2) cells).
    assert _distance_to(samples, TABLE).min() >= RADIUS - math.sqrt(2.0) * RES
    assert _distance_to(samples, SOFA).min() >= RADIUS - math.sqrt(2.0) * RES
    # The shortcuts kept the margin where there was room for it.
    assert plan.min_clearance_m >= RADIUS + 0.05 - 1e-9


def test_clearance_cost_keeps_the_search_away_from_furniture() -> None:
    grid = OccupancyGrid.from_footprints([TABLE], ROOM, RES)
    start, goal = (1.0, 3.0), (4.0, 3.1)
    plain = PlannerParams(clearance_weight=0.0, shortcut=False)
    careful = PlannerParams(clearance_weight=4.0, shortcut=False)
    near = _plan(plan_path(grid, start, goal, params=plain))
    away = _plan(plan_path(grid, start, goal, params=careful))
    _assert_valid(grid, near, start, goal)
    _assert_valid(grid, away, start, goal)
    # The plain shortest path brushes the table at the robot's radius; the
    # weighted one stays near the preferred clearance, on a longer way.
    assert near.min_clearance_m < RADIUS + RES
    assert away.min_clearance_m > 0.4
    assert away.length_m > near.length_m


def test_path_goes_around_the_end_of_a_wall() -> None:
    wall = Footprint(center_xy_m=(2.5, 2.0), size_m=(0.1, 4.0), name="wall")
    grid = OccupancyGrid.from_footprints([wall], ROOM, RES)
    start, goal = (1.0, 1.0), (4.0, 1.0)
    plan = _plan(plan_path(grid, start, goal))
    samples = _assert_valid(grid, plan, start, goal)
    # The wall reaches y = 4 m: the base passes beyond it by its radius.
    assert samples[:, 1].max() >= 4.0 + RADIUS
    assert _crossing_y(plan, 2.5) >= 4.0 + RADIUS
    # No shorter than the two straight lines over the wall's end at the radius,
    # and not much longer (the wall's thickness, the discs' corners).
    shortest = 2.0 * math.hypot(1.5, 3.0 + RADIUS)
    assert shortest < plan.length_m < 1.12 * shortest


@pytest.mark.parametrize("gap_m", [0.5, 0.8, 1.2])
def test_path_goes_through_a_gap_wide_enough(gap_m: float) -> None:
    grid = OccupancyGrid.from_footprints(_wall_with_gap(3.5, gap_m), ROOM, RES)
    start, goal = (1.0, 1.0), (4.0, 1.5)
    plan = _plan(plan_path(grid, start, goal))
    _assert_valid(grid, plan, start, goal)
    # Through the gap, at least a radius from both of its sides (to within the
    # rasterisation's cell).
    y = _crossing_y(plan, 2.5)
    assert abs(y - 3.5) <= 0.5 * gap_m - RADIUS + RES
    # No shorter than the two straight lines through the lowest point the base's
    # centre can pass the gap at, and not much longer.
    low = (2.5, 3.5 - (0.5 * gap_m - RADIUS))
    shortest = math.dist(start, low) + math.dist(low, goal)
    assert shortest - RES < plan.length_m < 1.12 * shortest


@pytest.mark.parametrize("gap_m", [0.2, 0.35, 0.4])
def test_gap_narrower_than_the_robot_is_no_path(gap_m: float) -> None:
    assert gap_m < 2.0 * RADIUS
    grid = OccupancyGrid.from_footprints(_wall_with_gap(3.5, gap_m), ROOM, RES)
    outcome = plan_path(grid, (1.0, 1.0), (4.0, 1.5))
    assert isinstance(outcome, NoPath)
    assert outcome.reason == "no_path"
    assert "0.219 m" in outcome.message
    # The start's side of the wall is what the robot can reach: about
    # (2.45 - 2 * 0.22) m x (6 - 2 * 0.22) m.
    reached_m2 = float(outcome.message.split("cells (")[1].split(" m^2")[0])
    assert reached_m2 == pytest.approx(
        (2.45 - 2 * RADIUS) * (6.0 - 2 * RADIUS), rel=0.1
    )


def test_blocked_start_and_goal_are_reported() -> None:
    grid = OccupancyGrid.from_footprints([TABLE], ROOM, RES)
    free = (1.0, 1.0)
    on_table = plan_path(grid, (2.5, 3.0), free)
    assert isinstance(on_table, NoPath) and on_table.reason == "start_blocked"
    assert "(2.50, 3.00) m is 0.000 m" in on_table.message
    assert "0.219 m" in on_table.message
    # Beside the table, closer than the radius (0.1 m off its long side).
    beside = plan_path(grid, (2.5, 3.5), free)
    assert isinstance(beside, NoPath) and beside.reason == "start_blocked"
    near_wall = plan_path(grid, free, (0.1, 4.0))
    assert isinstance(near_wall, NoPath) and near_wall.reason == "goal_blocked"
    assert "goal (0.10, 4.00) m" in near_wall.message
    outside = plan_path(grid, (-2.0, 1.0), free)
    assert isinstance(outside, NoPath) and outside.reason == "start_blocked"
    assert "outside the map" in outside.message
    # Both blocked: the start is reported.
    both = plan_path(grid, (2.5, 3.0), (0.1, 4.0))
    assert isinstance(both, NoPath) and both.reason == "start_blocked"


def test_nearest_free_moves_a_blocked_start_off_the_table() -> None:
    grid = OccupancyGrid.from_footprints([TABLE], ROOM, RES)
    moved = nearest_free(grid, (2.5, 3.3), RADIUS)
    assert moved is not None
    assert grid.is_free(moved, RADIUS)
    # Off the table's near long side (y = 3.4 m) by the radius, within a cell.
    assert moved[0] == pytest.approx(2.5, abs=RES)
    assert 3.4 + RADIUS <= moved[1] <= 3.4 + RADIUS + 2 * RES
    assert _plan(plan_path(grid, moved, (1.0, 1.0))).min_clearance_m >= RADIUS
    # A free point is its own cell's centre.
    free = nearest_free(grid, (1.01, 1.02), RADIUS)
    assert free is not None
    np.testing.assert_allclose(free, grid.center_of(grid.cell_of((1.01, 1.02))))
    tiny = OccupancyGrid.from_footprints([], ((0.0, 0.0), (0.3, 0.3)), RES)
    assert nearest_free(tiny, (0.15, 0.15), RADIUS) is None


def test_start_and_goal_in_one_cell() -> None:
    grid = OccupancyGrid.from_footprints([], ROOM, RES)
    plan = _plan(plan_path(grid, (2.0, 2.0), (2.01, 2.02)))
    np.testing.assert_array_equal(plan.waypoints_xy, [[2.0, 2.0], [2.01, 2.02]])
    assert plan.length_m == pytest.approx(math.hypot(0.01, 0.02))


def test_planning_is_deterministic() -> None:
    start, goal = (0.6, 0.6), (4.4, 5.4)
    first = _plan(
        plan_path(OccupancyGrid.from_footprints([TABLE, SOFA], ROOM, RES), start, goal)
    )
    second = _plan(
        plan_path(OccupancyGrid.from_footprints([TABLE, SOFA], ROOM, RES), start, goal)
    )
    np.testing.assert_array_equal(first.waypoints_xy, second.waypoints_xy)
    assert first.length_m == second.length_m
    assert first.min_clearance_m == second.min_clearance_m


def test_large_room_plans_fast() -> None:
    furniture = [
        Footprint(center_xy_m=(5.0, 5.0), size_m=(1.2, 0.8), name="table"),
        Footprint(center_xy_m=(3.0, 7.0), size_m=(2.0, 0.9), yaw_rad=0.5, name="sofa"),
        Footprint(center_xy_m=(7.0, 3.0), size_m=(1.2, 0.8), yaw_rad=1.0),
        *(
            Footprint(center_xy_m=(x, 8.5), size_m=(0.1, 3.0), name="shelf")
            for x in (6.0, 8.0)
        ),
    ]
    room = ((0.0, 0.0), (10.0, 10.0))
    start, goal = (0.5, 0.5), (7.0, 9.5)
    best_s = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        grid = OccupancyGrid.from_footprints(furniture, room, RES)
        outcome = plan_path(grid, start, goal)
        best_s = min(best_s, time.perf_counter() - t0)
    assert grid.occupied.size > 40_000
    _assert_valid(grid, _plan(outcome), start, goal)
    assert best_s < 0.2


def test_params_validate_and_parse() -> None:
    with pytest.raises(ValueError, match="preferred_clearance_m"):
        PlannerParams(preferred_clearance_m=0.0)
    with pytest.raises(ValueError, match="clearance_weight"):
        PlannerParams(clearance_weight=-1.0)
    parsed = parse_spec(
        PlannerParams, {"clearance_weight": 1.5}, source=None, what="planner"
    )
    assert parsed == PlannerParams(clearance_weight=1.5)
    with pytest.raises(ConfigError):
        parse_spec(PlannerParams, {"weight": 1.5}, source=None, what="planner")
    with pytest.raises(ValueError, match="reason"):
        NoPath(reason="lost", message="")  # type: ignore[arg-type]
    grid = OccupancyGrid.from_footprints([], ROOM, RES)
    with pytest.raises(ValueError, match="robot_radius_m"):
        plan_path(grid, (1.0, 1.0), (2.0, 2.0), robot_radius_m=0.0)
    with pytest.raises(ValueError, match="margin_m"):
        plan_path(grid, (1.0, 1.0), (2.0, 2.0), margin_m=-0.1)
    with pytest.raises(ValueError, match="start_xy"):
        plan_path(grid, (math.nan, 1.0), (2.0, 2.0))
