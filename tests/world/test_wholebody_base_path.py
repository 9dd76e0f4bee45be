"""The base path goal (pure pursuit) on the simulated HSR.

The test path is an L behind the robot, away from the coffee table (near edge at
x = 0.45 m): 0.7 m sideways to the left, then 0.8 m back, ending turned to face
+x again. Every run is a few tens of seconds of sim time at most (well under a
second of wall time).
"""

from __future__ import annotations

import ast
import itertools
import math
import re
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray

from common import REPO_ROOT
from world import HSR, Sim
from world.rotations import wrap_angle
from world.wholebody.base_path import TIMEOUT_MARGIN_S, BasePathExecutor, Polyline
from world.wholebody.context import ExecutorContext
from world.wholebody.goals import BasePathGoal, GoalState, MotionOutcome, MotionResult
from world.wholebody.server import EXECUTORS, WholeBodyServer

FloatArray = NDArray[np.float64]

#: The test path's waypoints relative to the base's start (x, y) [m]: sideways,
#: then backwards; the middle one is a 90-degree corner.
PATH_OFFSETS_M = ((0.0, 0.0), (0.0, 0.7), (-0.8, 0.7))
#: Final heading: back to facing the table [rad].
FINAL_YAW_RAD = 0.0
#: The base never leaves this corridor around the path [m] (the brief's 0.1 m).
CORRIDOR_M = 0.1
#: At the corner the base still drives at least this fraction of its top speed.
CORNER_SPEED_FRACTION = 0.75
#: Driving the path takes at most its length at top speed plus this [s]: the
#: ramps at both ends (1 s each at 0.2 m/s^2, half of it lost) and the 180-degree
#: turn to the final heading over the last lookahead (3 s at 1 rad/s and
#: 1.5 rad/s^2, then the proportional tail into the tolerance); measured 4.2 s.
#: Stopping at the corner would cost 3 s more (the slow approach into a stop).
TIME_MARGIN_S = 5.0
#: While facing the travel direction the heading stays this close to the
#: segment's direction over the second half of each segment [rad].
FACING_TOL_RAD = math.radians(15.0)
#: Without ``face_travel`` the heading stays this close to the final heading.
HOLD_HEADING_TOL_RAD = math.radians(2.0)
#: Measured speed may exceed the command by this fraction (the servo's overshoot).
SPEED_SLACK = 1.05
#: Equal up to rounding [m].
EXACT_M = 1e-9


@dataclass(frozen=True, slots=True, kw_only=True)
class Trace:
    """One driven goal: the result and the base after every control period.

    Attributes:
        goal: the goal driven.
        result: how it ended.
        start_time_s: sim time the goal was sent [s].
        time_s: sim time of each sample (n,) [s].
        xy_m: base position (n, 2) [m].
        yaw_rad: base heading (n,) [rad].
        speed_mps: measured base speed (n,) [m/s].
        step_yaw_rad: base heading at each control step, as the executor read it
            (n,) [rad] (the sample before, or the start).
    """

    goal: BasePathGoal
    result: MotionResult
    start_time_s: float
    time_s: FloatArray
    xy_m: FloatArray
    yaw_rad: FloatArray
    speed_mps: FloatArray
    step_yaw_rad: FloatArray


@pytest.fixture(scope="module")
def rig() -> Iterator[tuple[Sim, HSR, WholeBodyServer]]:
    sim = Sim.load("coffee_table", "noodle_box")
    hsr = HSR(sim)
    server = WholeBodyServer(sim, hsr)
    yield sim, hsr, server
    sim.close()


def _path_goal(hsr: HSR, **kwargs: Any) -> BasePathGoal:
    """The test path from where the base stands now."""
    pose = hsr.base_pose()
    waypoints = tuple((pose.x_m + dx, pose.y_m + dy) for dx, dy in PATH_OFFSETS_M)
    return BasePathGoal(
        waypoints_xy_m=waypoints, yaw_rad=kwargs.pop("yaw_rad", FINAL_YAW_RAD), **kwargs
    )


def _drive(
    rig: tuple[Sim, HSR, WholeBodyServer], budget_s: float = 60.0, **kwargs: Any
) -> Trace:
    """Reset, send the test path goal (``kwargs`` its fields) and run it out."""
    sim, hsr, server = rig
    sim.reset(0)
    goal = _path_goal(hsr, **kwargs)
    t0 = sim.time_s
    server.send_goal(goal)
    samples: list[tuple[float, float, float, float, float]] = []
    step_yaw = [hsr.base_pose().yaw_rad]
    while server.state is GoalState.ACTIVE:
        assert sim.time_s < t0 + budget_s, "the server never finished the goal"
        sim.advance(server.period_s)
        pose, velocity = hsr.base_pose(), hsr.base_velocity()
        speed = math.hypot(float(velocity[0]), float(velocity[1]))
        samples.append((sim.time_s, pose.x_m, pose.y_m, pose.yaw_rad, speed))
        step_yaw.append(pose.yaw_rad)
    assert server.result is not None
    data = np.array(samples)
    return Trace(
        goal=goal,
        result=server.result,
        start_time_s=t0,
        time_s=data[:, 0],
        xy_m=data[:, 1:3],
        yaw_rad=data[:, 3],
        speed_mps=data[:, 4],
        step_yaw_rad=np.array(step_yaw[:-1]),
    )


def _distance_to_path(waypoints: FloatArray, points: FloatArray) -> FloatArray:
    """Distance of each point (n, 2) to the polyline through ``waypoints`` [m]."""
    best = np.full(len(points), np.inf)
    for a, b in itertools.pairwise(waypoints):
        ab = b - a
        t = np.clip((points - a) @ ab / (ab @ ab), 0.0, 1.0)
        best = np.minimum(best, np.linalg.norm(points - (a + t[:, None] * ab), axis=1))
    return best


@pytest.fixture(scope="module")
def driven(rig: tuple[Sim, HSR, WholeBodyServer]) -> Trace:
    """The test path with the default settings (facing the travel direction)."""
    return _drive(rig)


@pytest.fixture(scope="module")
def driven_heading_held(rig: tuple[Sim, HSR, WholeBodyServer]) -> Trace:
    """The test path without ``face_travel``."""
    return _drive(rig, face_travel=False)


# ------------------------------------------------------------------ goal
@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"waypoints_xy_m": ((0.0, 0.0),)}, "at least 2 waypoints"),
        ({"waypoints_xy_m": ()}, "at least 2 waypoints"),
        ({"waypoints_xy_m": ((0.0, 0.0), (1.0, math.nan))}, r"waypoints_xy_m\[1\]"),
        ({"waypoints_xy_m": ((0.0, 0.0), (1.0, 2.0, 3.0))}, r"\(x, y\) pairs"),
        ({"waypoints_xy_m": ((0.0, 0.0), ("a", 1.0))}, r"\(x, y\) pairs"),
        ({"yaw_rad": math.inf}, "yaw_rad must be finite"),
        ({"lookahead_m": 0.0}, "lookahead_m must be a positive number"),
        ({"max_speed_mps": -0.1}, "max_speed_mps must be a positive number"),
        ({"tolerance_m": 0.0}, "tolerance_m must be a positive number"),
        ({"tolerance_rad": math.nan}, "tolerance_rad must be a positive number"),
        ({"timeout_s": 0.0}, "timeout_s must be a positive number"),
        ({"tracking_limit_m": -1.0}, "tracking_limit_m must be a positive number"),
    ],
)
def test_bad_goals_raise_value_error(kwargs: dict[str, Any], match: str) -> None:
    fields: dict[str, Any] = {"waypoints_xy_m": ((0.0, 0.0), (1.0, 0.0))}
    fields["yaw_rad"] = 0.0
    fields.update(kwargs)
    with pytest.raises(ValueError, match=match):
        BasePathGoal(**fields)


def test_a_good_goal_keeps_its_waypoints_as_float_pairs() -> None:
    goal = BasePathGoal(waypoints_xy_m=np.array([[0, 0], [1, 2]]), yaw_rad=0.0)  # type: ignore[arg-type]
    assert goal.waypoints_xy_m == ((0.0, 0.0), (1.0, 2.0))
    assert all(type(v) is float for p in goal.waypoints_xy_m for v in p)
    assert goal.face_travel
    assert goal.timeout_s is None and goal.max_speed_mps is None


def test_the_server_drives_path_goals_with_the_path_executor() -> None:
    assert EXECUTORS[BasePathGoal] is BasePathExecutor
    path = REPO_ROOT / "world" / "wholebody" / "base_path.py"
    imported = {
        node.module
        for node in ast.walk(ast.parse(path.read_text()))
        if isinstance(node, ast.ImportFrom) and node.module
    }
    assert "world.wholebody.server" not in imported  # the executor contract


# -------------------------------------------------------------- polyline
def test_polyline_length_points_and_windowed_projection() -> None:
    # A U: out along x, up, back along x 0.2 m beside the way out.
    path = Polyline(
        np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [1.0, 0.2], [0, 0.2]])
    )
    assert path.length_m == pytest.approx(2.2, abs=EXACT_M)  # the repeat is dropped
    np.testing.assert_allclose(path.point_at(1.1), [1.0, 0.1], atol=EXACT_M)
    np.testing.assert_allclose(path.point_at(-1.0), [0.0, 0.0], atol=EXACT_M)
    np.testing.assert_allclose(path.point_at(5.0), [0.0, 0.2], atol=EXACT_M)
    here = np.array([0.3, 0.15])  # nearer the way back than the way out
    s, distance = path.project(here, 0.0, path.length_m)
    assert (s, distance) == pytest.approx((1.2 + 0.7, 0.05), abs=EXACT_M)
    # Searched forward from the start only, the way out is the nearest.
    s, distance = path.project(here, 0.0, 0.5)
    assert (s, distance) == pytest.approx((0.3, 0.15), abs=EXACT_M)
    # A path that goes nowhere is its one point.
    still = Polyline(np.array([[1.0, 2.0], [1.0, 2.0]]))
    assert still.length_m == 0.0
    np.testing.assert_allclose(still.point_at(0.5), [1.0, 2.0], atol=EXACT_M)
    assert still.project(np.array([1.0, 2.5]), 0.0, 1.0) == pytest.approx((0.0, 0.5))


def test_a_path_that_goes_nowhere_turns_in_place(
    rig: tuple[Sim, HSR, WholeBodyServer],
) -> None:
    sim, hsr, server = rig
    sim.reset(0)
    pose = hsr.base_pose()
    here = (pose.x_m, pose.y_m)
    server.send_goal(BasePathGoal(waypoints_xy_m=(here, here), yaw_rad=math.pi / 2))
    sim.advance(10.0)
    assert server.result is not None
    assert server.result.outcome is MotionOutcome.SUCCEEDED, server.result.message
    end = hsr.base_pose()
    assert math.hypot(end.x_m - here[0], end.y_m - here[1]) < 0.01
    assert abs(wrap_angle(end.yaw_rad - math.pi / 2)) < 0.02


# ------------------------------------------------------------ the drive
def test_the_base_reaches_the_goal_within_tolerance(driven: Trace) -> None:
    result, goal = driven.result, driven.goal
    assert result.outcome is MotionOutcome.SUCCEEDED, result.message
    end = np.array(goal.waypoints_xy_m[-1])
    error = float(np.linalg.norm(driven.xy_m[-1] - end))
    assert error < goal.tolerance_m
    assert result.error_m == pytest.approx(error, abs=1e-3)
    # Every sample of feedback: carrot and base at z 0, fraction of path ahead.
    feedback = result.feedback
    assert len(feedback) == len(driven.time_s)
    assert feedback[0].phase == pytest.approx(1.0, abs=0.01)
    assert feedback[-1].phase == pytest.approx(0.0, abs=0.01)
    np.testing.assert_allclose(feedback[-1].planned_world, [*end, 0.0], atol=EXACT_M)


def test_the_final_heading_is_reached(driven: Trace) -> None:
    # The base faced -x on the last segment and turned back to face +x.
    assert abs(wrap_angle(float(driven.yaw_rad[-1]) - FINAL_YAW_RAD)) < (
        driven.goal.tolerance_rad
    )
    assert np.max(np.abs(driven.yaw_rad)) > math.radians(150.0)


def test_the_base_stays_in_a_corridor_around_the_path(driven: Trace) -> None:
    waypoints = np.array(driven.goal.waypoints_xy_m)
    off_path = _distance_to_path(waypoints, driven.xy_m)
    assert off_path.max() < CORRIDOR_M
    # The feedback's cross-track error is the distance to the path, each period.
    executed = np.array([f.executed_world[:2] for f in driven.result.feedback])
    cross_track = np.array([f.cross_track_m for f in driven.result.feedback])
    np.testing.assert_allclose(
        cross_track, _distance_to_path(waypoints, executed), atol=EXACT_M
    )
    # The corner is cut, but not by more than the corridor.
    assert cross_track.max() > 0.01


def test_the_base_does_not_stop_at_the_middle_waypoint(
    driven: Trace, rig: tuple[Sim, HSR, WholeBodyServer]
) -> None:
    _sim, hsr, _server = rig
    top = hsr.spec.base.max_linear_speed_mps
    corner = np.array(driven.goal.waypoints_xy_m[1])
    nearest = int(np.argmin(np.linalg.norm(driven.xy_m - corner, axis=1)))
    assert driven.speed_mps[nearest] > CORNER_SPEED_FRACTION * top
    assert driven.speed_mps.max() < top * SPEED_SLACK
    waypoints = np.array(driven.goal.waypoints_xy_m)
    length = float(np.sum(np.linalg.norm(np.diff(waypoints, axis=0), axis=1)))
    elapsed = driven.result.time_s - driven.start_time_s
    assert length / top < elapsed < length / top + TIME_MARGIN_S


def test_the_command_ramps_within_the_acceleration_limit(
    driven: Trace, rig: tuple[Sim, HSR, WholeBodyServer]
) -> None:
    _sim, hsr, server = rig
    limits = hsr.spec.base
    command = np.array([f.base_velocity for f in driven.result.feedback])
    c, s = np.cos(driven.step_yaw_rad), np.sin(driven.step_yaw_rad)
    world = np.column_stack(
        (c * command[:, 0] - s * command[:, 1], s * command[:, 0] + c * command[:, 1])
    )
    change = np.linalg.norm(np.diff(world, axis=0, prepend=0.0), axis=1)
    step = limits.max_linear_acceleration_mps2 * server.period_s
    assert change.max() < step * (1.0 + 1e-9)
    assert change.max() > 0.99 * step  # it does accelerate as hard as allowed
    assert np.linalg.norm(world, axis=1).max() < (
        limits.max_linear_speed_mps * (1.0 + 1e-9)
    )


def _second_halves(trace: Trace) -> list[tuple[NDArray[np.bool_], float]]:
    """Per segment: the samples on its second half, and its direction [rad]."""
    waypoints = np.array(trace.goal.waypoints_xy_m)
    halves = []
    for a, b in itertools.pairwise(waypoints):
        ab = b - a
        t = (trace.xy_m - a) @ ab / (ab @ ab)
        near = _distance_to_path(np.array([a, b]), trace.xy_m) < CORRIDOR_M
        # Short of the last lookahead, where the carrot is round the corner (or
        # at the goal) and the heading turns for what comes next.
        end = 1.0 - trace.goal.lookahead_m / float(np.linalg.norm(ab))
        halves.append(((t > 0.5) & (t < end) & near, math.atan2(ab[1], ab[0])))
    return halves


def test_the_base_faces_the_travel_direction_while_driving(driven: Trace) -> None:
    for on_half, direction in _second_halves(driven):
        assert on_half.sum() > 50  # 0.5 s of samples at least
        error = np.abs([wrap_angle(y - direction) for y in driven.yaw_rad[on_half]])
        assert error.max() < FACING_TOL_RAD, math.degrees(direction)


def test_without_face_travel_the_heading_goes_to_the_final_one(
    driven_heading_held: Trace,
) -> None:
    trace = driven_heading_held
    assert trace.result.outcome is MotionOutcome.SUCCEEDED, trace.result.message
    # The final heading is the start's: the base drives sideways and backwards.
    error = np.abs([wrap_angle(y - FINAL_YAW_RAD) for y in trace.yaw_rad])
    assert error.max() < HOLD_HEADING_TOL_RAD
    off_path = _distance_to_path(np.array(trace.goal.waypoints_xy_m), trace.xy_m)
    assert off_path.max() < CORRIDOR_M


def test_max_speed_caps_the_speed(rig: tuple[Sim, HSR, WholeBodyServer]) -> None:
    trace = _drive(rig, max_speed_mps=0.1)
    assert trace.result.outcome is MotionOutcome.SUCCEEDED, trace.result.message
    assert trace.speed_mps.max() < 0.1 * SPEED_SLACK
    assert trace.speed_mps.max() > 0.1 * CORNER_SPEED_FRACTION
    off_path = _distance_to_path(np.array(trace.goal.waypoints_xy_m), trace.xy_m)
    assert off_path.max() < CORRIDOR_M


# ----------------------------------------------------------- the endings
def test_a_goal_out_of_time_times_out(rig: tuple[Sim, HSR, WholeBodyServer]) -> None:
    trace = _drive(rig, timeout_s=2.0)
    result = trace.result
    assert result.outcome is MotionOutcome.TIMEOUT, result.message
    assert "after 2.0 s" in result.message
    assert result.time_s - trace.start_time_s == pytest.approx(2.0, abs=0.05)
    assert 0.05 < result.base_travel_m < 0.5  # it was on its way
    assert result.error_m > 0.5


def test_the_default_timeout_scales_with_the_path(
    rig: tuple[Sim, HSR, WholeBodyServer],
) -> None:
    sim, hsr, server = rig
    sim.reset(0)
    goal = _path_goal(hsr, max_speed_mps=0.1)
    context = ExecutorContext.for_robot(hsr, server.params, server.kinematics)
    executor = BasePathExecutor(context, goal, [])
    assert executor.path_length_m == pytest.approx(1.5, abs=1e-6)
    assert executor.timeout_s == pytest.approx(2.0 * 1.5 / 0.1 + TIMEOUT_MARGIN_S)


def test_straying_from_the_path_is_a_tracking_error(
    rig: tuple[Sim, HSR, WholeBodyServer],
) -> None:
    # The corner cut (a few cm) is more than this limit.
    trace = _drive(rig, tracking_limit_m=0.02)
    result = trace.result
    assert result.outcome is MotionOutcome.TRACKING_ERROR, result.message
    assert result.feedback[-1].cross_track_m > 0.02
    assert all(f.cross_track_m <= 0.02 for f in result.feedback[:-1])
    corner = np.array(trace.goal.waypoints_xy_m[1])
    assert np.linalg.norm(trace.xy_m[-1] - corner) < trace.goal.lookahead_m


def test_a_path_that_starts_away_from_the_base_is_refused(
    rig: tuple[Sim, HSR, WholeBodyServer],
) -> None:
    sim, hsr, server = rig
    sim.reset(0)
    pose = hsr.base_pose()
    goal = BasePathGoal(
        waypoints_xy_m=((pose.x_m - 0.5, pose.y_m), (pose.x_m - 1.0, pose.y_m)),
        yaw_rad=0.0,
    )
    server.send_goal(goal)
    assert server.state is GoalState.DONE
    assert server.result is not None
    assert server.result.outcome is MotionOutcome.TRACKING_ERROR
    assert "from the path's start" in server.result.message
    assert server.feedback_history == ()
    assert np.all(hsr.base_velocity_command() == 0.0)


# ------------------------------------------------------------------ docs
def test_the_docs_example_drives_its_path(capsys: pytest.CaptureFixture[str]) -> None:
    text = (REPO_ROOT / "docs" / "wholebody.md").read_text()
    section = text.split("## Driving the base along a path", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S)
    assert code is not None
    exec(compile(code.group(1), "docs/wholebody.md", "exec"), {})
    assert "succeeded" in capsys.readouterr().out
