"""``retreat`` on the simulated HSR: lift, back away, fold; failures; preemption."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from py_trees.common import Status

from executive.trial.rig import Rig
from skills.errors import SkillSetupError
from skills.failure import FailureReason
from skills.pregrasp import Pregrasp
from skills.retreat import Retreat, RetreatParams
from skills.target import Target
from tests.skills.lifecycle import LifecycleTracker
from tests.skills.robot_rig import (
    PARAMS_LINE,
    SkillDriver,
    assert_fresh_failure,
    assert_left_safe,
    assert_param_error,
    load_one_skill,
    one_skill_tree,
    preempt_while_moving,
    set_target,
)
from world import ARM_JOINTS

#: The lift is a straight move to within the goal's tolerance (0.01 m) [m].
LIFT_TOL_M = 0.011
#: The base goal's position tolerance (BasePoseGoal default 0.01 m) [m].
BASE_TOL_M = 0.011
#: Joints end within the configuration goal's tolerance (0.01) plus settling.
JOINT_TOL = 0.012


def _at_pregrasp(rig: Rig) -> SkillDriver:
    """The arm at the dining table's pregrasp configuration, as before a grasp."""
    driver = SkillDriver(rig, seed=0)
    set_target(
        Target(
            position_world=np.array([0.62, 0.078, 0.78]),
            table_height_m=0.74,
            size_m=np.array([0.13, 0.10, 0.07]),
        )
    )
    assert driver.run_skill(Pregrasp()) == Status.SUCCESS
    return driver


def _run_recording_phases(
    driver: SkillDriver, retreat: Retreat
) -> tuple[Status, list[tuple[str, np.ndarray]]]:
    """Run to the end; each phase with the grasp point where it started."""
    driver.setup(retreat)
    seen: list[tuple[str, np.ndarray]] = []
    end = driver.sim.time_s + 40.0
    while driver.sim.time_s < end:
        here = driver.robot.server.grasp_point_world()
        status = driver.tick(retreat)
        if retreat.phase and (not seen or seen[-1][0] != retreat.phase):
            seen.append((retreat.phase, here))
        if status != Status.RUNNING:
            return status, seen
    raise AssertionError(f"retreat still running: {seen}")


def test_lifecycle(rig: Rig) -> None:
    driver = _at_pregrasp(rig)
    retreat = Retreat()
    tracker = LifecycleTracker(retreat)
    driver.setup(retreat)
    assert driver.run(retreat, max_s=40.0) == Status.SUCCESS
    assert driver.tick_n(retreat, 3) == Status.RUNNING  # again: lifts from 'go'
    retreat.stop(Status.INVALID)
    tracker.assert_valid()
    assert tracker.count("setup") == 1
    assert tracker.count("initialise") == 2
    assert tracker.terminations() == [Status.SUCCESS, Status.INVALID]


def test_lifts_backs_away_and_folds(rig: Rig) -> None:
    driver = _at_pregrasp(rig)
    hsr = rig.robot.hsr
    start = hsr.base_pose()
    hand0 = rig.robot.server.grasp_point_world()
    retreat = Retreat()
    status, phases = _run_recording_phases(driver, retreat)
    assert status == Status.SUCCESS, retreat.feedback_message
    p = retreat.params
    assert [name for name, _ in phases] == [
        "lift",
        "back away",
        f"to {p.configuration}",
    ]
    # The hand rose straight up by lift_m before the base moved.
    hand_after_lift = phases[1][1]
    rise = hand_after_lift - hand0
    assert rise[2] == pytest.approx(p.lift_m, abs=LIFT_TOL_M)
    assert math.hypot(rise[0], rise[1]) < LIFT_TOL_M
    # The base backed away along its heading, heading unchanged.
    end = hsr.base_pose()
    back = np.array([start.x_m - end.x_m, start.y_m - end.y_m])
    heading = np.array([math.cos(start.yaw_rad), math.sin(start.yaw_rad)])
    assert float(back @ heading) == pytest.approx(p.back_m, abs=BASE_TOL_M)
    assert end.yaw_rad == pytest.approx(start.yaw_rad, abs=0.02)
    # And the arm is folded.
    wanted = hsr.configuration(p.configuration)
    here = hsr.joint_state(ARM_JOINTS).positions
    for joint in ARM_JOINTS:
        assert here[joint] == pytest.approx(wanted[joint], abs=JOINT_TOL), joint


def test_zero_lift_and_back_only_fold(rig: Rig) -> None:
    driver = _at_pregrasp(rig)
    start = rig.robot.hsr.base_pose()
    retreat = Retreat(params=RetreatParams(lift_m=0.0, back_m=0.0))
    status, phases = _run_recording_phases(driver, retreat)
    assert status == Status.SUCCESS
    assert [name for name, _ in phases] == ["to go"]
    end = rig.robot.hsr.base_pose()
    assert math.hypot(end.x_m - start.x_m, end.y_m - start.y_m) < BASE_TOL_M


def test_too_short_a_budget_is_a_timeout(rig: Rig) -> None:
    driver = _at_pregrasp(rig)
    retreat = Retreat(params=RetreatParams(timeout_s=0.5))
    assert driver.run_skill(retreat) == Status.FAILURE
    failure = assert_fresh_failure(retreat, driver.sim.time_s)
    assert failure.reason is FailureReason.TIMEOUT
    assert failure.message.startswith("lift: ")


@pytest.mark.parametrize("phase", ["lift", "back away"])
def test_preempted_while_moving_leaves_the_robot_safe(rig: Rig, phase: str) -> None:
    driver = _at_pregrasp(rig)
    retreat = Retreat()
    driver.setup(retreat)
    while retreat.phase != phase:
        assert driver.tick(retreat) == Status.RUNNING
    preempt_while_moving(driver, retreat)
    assert_left_safe(driver, had_server_goal=True)


def test_an_unknown_configuration_fails_at_setup(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)
    with pytest.raises(SkillSetupError, match="'tucked'"):
        driver.setup(Retreat(params=RetreatParams(configuration="tucked")))


def test_params_from_yaml(tmp_path: Path) -> None:
    path = one_skill_tree(tmp_path, "retreat", "back_m: 0.4\nconfiguration: neutral")
    retreat = load_one_skill(path)
    assert isinstance(retreat, Retreat)
    assert retreat.params == RetreatParams(back_m=0.4, configuration="neutral")
    error = assert_param_error(
        tmp_path, "retreat", "distance_m: 0.3", line=PARAMS_LINE, mentions="distance_m"
    )
    assert "back_m" in error.choices
    assert_param_error(
        tmp_path, "retreat", "lift_m: [0.05]", line=PARAMS_LINE, mentions="lift_m"
    )
