"""``align`` on the simulated HSR: the target ends up in front of the shoulder."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from py_trees.common import Status

from executive.trees.success import Thresholds
from executive.trial.rig import Rig
from skills.align import Align, AlignParams
from skills.detect import Detect
from skills.errors import MissingInputError, SkillSetupError
from skills.failure import FailureReason
from skills.target import Target
from tests.skills.fakes import make_context
from tests.skills.lifecycle import LifecycleTracker
from tests.skills.robot_rig import (
    HOLD_CHECK_S,
    HOLD_DRIFT_M,
    PARAMS_LINE,
    STILL_BASE_SPEED,
    STILL_JOINT_SPEED,
    SkillDriver,
    assert_fresh_failure,
    assert_left_safe,
    assert_param_error,
    load_one_skill,
    one_skill_tree,
    preempt_while_moving,
    robot_motion,
    set_target,
)
from world.wholebody.goals import BasePoseGoal, GoalState

#: The dining table's near edge, x in the world [m] (configs/scenes).
NEAR_EDGE_X_M = 0.45
#: The base reaches its goal within the goal's tolerance (AlignParams.tolerance_m,
#: 0.01 m); the odometry then settles by a fraction of a millimetre [m].
POSITION_TOL_M = 0.011
#: Heading tolerance of the base goal (1 degree in skills/align.py) [rad].
HEADING_TOL_RAD = math.radians(1.0)


def _target(x_m: float, y_m: float, *, table_m: float = 0.74) -> Target:
    """A target on the table's real near edge (as detect reports it)."""
    return Target(
        position_world=np.array([x_m, y_m, table_m + 0.04]),
        table_height_m=table_m,
        size_m=np.array([0.13, 0.10, 0.07]),
        near_edge_world=np.array([NEAR_EDGE_X_M, 0.0, table_m]),
    )


def _in_base(driver: SkillDriver, point_world: np.ndarray) -> np.ndarray:
    pose = driver.robot.hsr.base_pose()
    c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
    dx, dy = point_world[0] - pose.x_m, point_world[1] - pose.y_m
    return np.array([c * dx + s * dy, -s * dx + c * dy])


def test_lifecycle(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)
    set_target(_target(0.62, -0.10))
    align = Align()
    tracker = LifecycleTracker(align)
    driver.setup(align)
    assert driver.run(align, max_s=20.0) == Status.SUCCESS
    set_target(_target(0.62, 0.20))
    assert driver.tick_n(align, 3) == Status.RUNNING
    align.stop(Status.INVALID)
    tracker.assert_valid()
    assert tracker.count("setup") == 1
    assert tracker.count("initialise") == 2
    assert tracker.terminations() == [Status.SUCCESS, Status.INVALID]


@pytest.mark.parametrize("seed", [0, 1])
def test_detected_target_ends_in_front_of_the_shoulder(rig: Rig, seed: int) -> None:
    driver = SkillDriver(rig, seed=seed)
    assert driver.run_skill(Detect()) == Status.SUCCESS
    target = driver.target()
    yaw0 = rig.robot.hsr.base_pose().yaw_rad
    align = Align()
    assert driver.run_skill(align) == Status.SUCCESS
    p = align.params
    pose = rig.robot.hsr.base_pose()
    assert pose.yaw_rad == pytest.approx(yaw0, abs=HEADING_TOL_RAD)
    ahead = _in_base(driver, target.position_world)
    assert ahead[1] == pytest.approx(p.lateral_offset_m, abs=POSITION_TOL_M)
    assert target.near_edge_world is not None
    edge_ahead = _in_base(driver, target.near_edge_world)[0]
    # Never closer to the edge than allowed; otherwise at the working distance.
    assert edge_ahead > p.min_edge_distance_m - POSITION_TOL_M
    at_reach = abs(ahead[0] - p.reach_high_m) < POSITION_TOL_M
    at_edge = abs(edge_ahead - p.min_edge_distance_m) < POSITION_TOL_M
    assert at_reach or at_edge, (ahead, edge_ahead)


@pytest.mark.parametrize(
    ("surface", "table_m", "forward_m"),
    [
        # high: min(0.62 - 0.60 reach, 0.45 - 0.40 edge) = 0.02 forward
        ("auto", 0.74, 0.02),
        # low (forced, or auto below 0.55 m): 0.62 - 0.66 = -0.04, it backs up
        ("low", 0.74, -0.04),
        ("auto", 0.42, -0.04),
    ],
)
def test_surface_class_sets_the_working_distance(
    rig: Rig, surface: str, table_m: float, forward_m: float
) -> None:
    driver = SkillDriver(rig, seed=0)
    set_target(_target(0.62, -0.20, table_m=table_m))
    align = Align(params=AlignParams(surface=surface))  # type: ignore[arg-type]
    assert driver.run_skill(align) == Status.SUCCESS
    goal = rig.robot.server.goal
    assert isinstance(goal, BasePoseGoal)
    assert goal.x_m == pytest.approx(forward_m, abs=1e-9)
    assert goal.y_m == pytest.approx(-0.20 - align.params.lateral_offset_m, abs=1e-9)
    pose = rig.robot.hsr.base_pose()
    assert pose.x_m == pytest.approx(forward_m, abs=POSITION_TOL_M)
    assert pose.y_m == pytest.approx(goal.y_m, abs=POSITION_TOL_M)


def test_target_out_of_reach_in_time_is_a_timeout(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)
    set_target(_target(0.62, 3.0))  # 3 m to the side at 0.2 m/s: ~15 s
    align = Align(params=AlignParams(timeout_s=2.0))
    assert driver.run_skill(align) == Status.FAILURE
    failure = assert_fresh_failure(align, driver.sim.time_s)
    assert failure.reason is FailureReason.TIMEOUT
    assert failure.message.startswith("drive: ")
    assert driver.sim.time_s == pytest.approx(2.0, abs=0.2)


def _drive_into_the_table(rig: Rig) -> tuple[SkillDriver, Align]:
    driver = SkillDriver(rig, seed=0)
    # A wrong estimate: the edge 1 m further than it is, so align drives in.
    set_target(
        Target(
            position_world=np.array([1.6, 0.078, 0.78]),
            table_height_m=0.74,
            size_m=np.zeros(3),
            near_edge_world=np.array([NEAR_EDGE_X_M + 1.0, 0.0, 0.74]),
        )
    )
    align = Align()
    assert driver.run_skill(align) == Status.FAILURE
    return driver, align


def test_edge_seen_too_far_drives_into_the_table_and_stops(rig: Rig) -> None:
    driver, align = _drive_into_the_table(rig)
    failure = assert_fresh_failure(align, driver.sim.time_s)
    assert failure.reason is FailureReason.COLLISION
    assert "safety stop" in failure.message
    # The robot's own senses stopped it at the table: it never saw the contact.
    assert rig.referee.max_robot_table_force_N > 0.0
    pose = rig.robot.hsr.base_pose()
    assert pose.x_m < NEAR_EDGE_X_M
    assert rig.robot.server.state is not GoalState.ACTIVE


def test_after_a_safety_stop_the_robot_eases_off_and_stays_safe(rig: Rig) -> None:
    driver, align = _drive_into_the_table(rig)
    assert align.failure is not None
    assert align.failure.reason is FailureReason.COLLISION
    ease_max_s = rig.robot.server.params.safety.ease_max_s
    assert ease_max_s <= 0.5
    threshold_N = Thresholds().strong_collision_N
    # Within ease_max_s the contact force (ground truth, which the robot does
    # not read) falls below the strong-collision threshold, and stays there.
    t_stop = driver.sim.time_s
    below_at: float | None = None
    while driver.sim.time_s < t_stop + ease_max_s + HOLD_CHECK_S:
        driver.advance(driver.sim.timestep_s * 10)
        force = rig.referee.robot_environment_force_N()
        if force < threshold_N and below_at is None:
            below_at = driver.sim.time_s
        if below_at is not None:
            assert force < threshold_N, f"pressing again: {force:.1f} N"
    assert below_at is not None and below_at - t_stop <= ease_max_s
    # Then it stands still and holds there.
    motion = robot_motion(rig.robot)
    assert motion.base < STILL_BASE_SPEED and motion.arm < STILL_JOINT_SPEED
    pose = rig.robot.hsr.base_pose()
    driver.advance(HOLD_CHECK_S)
    after = rig.robot.hsr.base_pose()
    assert math.hypot(after.x_m - pose.x_m, after.y_m - pose.y_m) < HOLD_DRIFT_M


def test_preempted_while_driving_leaves_the_robot_safe(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)
    set_target(_target(0.62, 0.25))
    align = Align()
    driver.setup(align)
    preempt_while_moving(driver, align)
    assert_left_safe(driver, had_server_goal=True)


def test_needs_a_robot_and_a_target(rig: Rig) -> None:
    with pytest.raises(SkillSetupError, match="needs the robot"):
        Align().setup(context=make_context())
    driver = SkillDriver(rig, seed=0)
    align = Align()
    driver.setup(align)
    with pytest.raises(MissingInputError, match="target_pose"):
        driver.tick(align)


def test_params_from_yaml(tmp_path: Path) -> None:
    path = one_skill_tree(tmp_path, "align", "surface: low\nreach_low_m: 0.7")
    align = load_one_skill(path)
    assert isinstance(align, Align)
    assert align.params == AlignParams(surface="low", reach_low_m=0.7)
    error = assert_param_error(
        tmp_path, "align", "standoff_m: 0.55", line=PARAMS_LINE, mentions="standoff_m"
    )
    assert "reach_high_m" in error.choices
    assert_param_error(
        tmp_path, "align", "timeout_s: soon", line=PARAMS_LINE, mentions="timeout_s"
    )
