"""``pregrasp`` on the simulated HSR: the surface's configuration, typed failures."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from py_trees.common import Status

from executive.trial.rig import Rig
from skills.errors import SkillSetupError
from skills.failure import FailureReason
from skills.pregrasp import Pregrasp, PregraspParams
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
from world.wholebody.goals import ArmConfigurationGoal, MotionOutcome

#: Joints end within the goal's tolerance (PregraspParams.tolerance_rad, 0.01) plus
#: what the servos settle by after the goal succeeded [m or rad].
JOINT_TOL = 0.012
#: Where the base stands for the configuration tests: 0.3 m further back than the
#: start, so the low configuration's hand (0.53 m ahead at 0.62 m) stays clear of
#: the dining table's edge at 0.45 m [m].
CLEAR_OF_TABLE_X_M = -0.3


def _target(table_m: float) -> Target:
    return Target(
        position_world=np.array([0.62, 0.078, table_m + 0.04]),
        table_height_m=table_m,
        size_m=np.array([0.13, 0.10, 0.07]),
    )


def _clear_of_table(rig: Rig) -> SkillDriver:
    driver = SkillDriver(rig, seed=0)
    rig.sim.set_robot_configuration({"odom_x": CLEAR_OF_TABLE_X_M})
    return driver


def _arm_at(rig: Rig, name: str) -> None:
    wanted = rig.robot.hsr.configuration(name)
    here = rig.robot.hsr.joint_state(ARM_JOINTS).positions
    for joint in ARM_JOINTS:
        assert here[joint] == pytest.approx(wanted[joint], abs=JOINT_TOL), joint


def test_lifecycle(rig: Rig) -> None:
    driver = _clear_of_table(rig)
    set_target(_target(0.74))
    pregrasp = Pregrasp()
    tracker = LifecycleTracker(pregrasp)
    driver.setup(pregrasp)
    assert driver.run(pregrasp, max_s=20.0) == Status.SUCCESS
    set_target(_target(0.42))  # now the low configuration: a new goal
    assert driver.tick_n(pregrasp, 3) == Status.RUNNING
    pregrasp.stop(Status.INVALID)
    tracker.assert_valid()
    assert tracker.count("setup") == 1
    assert tracker.count("initialise") == 2
    assert tracker.terminations() == [Status.SUCCESS, Status.INVALID]


@pytest.mark.parametrize(
    ("surface", "table_m", "configuration"),
    [
        ("auto", 0.74, "pregrasp_high"),  # the dining table
        ("auto", 0.42, "pregrasp_low"),  # a coffee table's height
        ("high", 0.42, "pregrasp_high"),  # forced
    ],
)
def test_moves_the_arm_to_the_surfaces_configuration(
    rig: Rig, surface: str, table_m: float, configuration: str
) -> None:
    driver = _clear_of_table(rig)
    set_target(_target(table_m))
    pregrasp = Pregrasp(params=PregraspParams(surface=surface))  # type: ignore[arg-type]
    assert driver.run_skill(pregrasp) == Status.SUCCESS
    goal = rig.robot.server.goal
    assert isinstance(goal, ArmConfigurationGoal)
    assert goal.name == configuration
    result = rig.robot.server.result
    assert result is not None and result.outcome is MotionOutcome.SUCCEEDED
    _arm_at(rig, configuration)
    assert pregrasp.feedback_message == "done"


def test_detected_dining_table_gets_the_high_configuration(rig: Rig) -> None:
    from skills.detect import Detect

    driver = SkillDriver(rig, seed=0)
    assert driver.run_skill(Detect()) == Status.SUCCESS
    assert driver.run_skill(Pregrasp()) == Status.SUCCESS
    _arm_at(rig, "pregrasp_high")


def test_low_configuration_at_a_high_table_is_a_collision(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)  # at the start, 0.45 m from the edge
    set_target(_target(0.74))
    pregrasp = Pregrasp(params=PregraspParams(surface="low"))
    assert driver.run_skill(pregrasp) == Status.FAILURE
    failure = assert_fresh_failure(pregrasp, driver.sim.time_s)
    assert failure.reason is FailureReason.COLLISION
    assert failure.message.startswith("to pregrasp_low: safety stop")


def test_too_short_a_budget_is_a_timeout(rig: Rig) -> None:
    driver = _clear_of_table(rig)
    set_target(_target(0.74))
    pregrasp = Pregrasp(params=PregraspParams(timeout_s=0.5))
    assert driver.run_skill(pregrasp) == Status.FAILURE
    failure = assert_fresh_failure(pregrasp, driver.sim.time_s)
    assert failure.reason is FailureReason.TIMEOUT
    assert "'pregrasp_high' not reached after" in failure.message


def test_preempted_while_moving_leaves_the_robot_safe(rig: Rig) -> None:
    driver = _clear_of_table(rig)
    set_target(_target(0.74))
    pregrasp = Pregrasp()
    driver.setup(pregrasp)
    preempt_while_moving(driver, pregrasp)
    assert_left_safe(driver, had_server_goal=True)


def test_an_unknown_configuration_fails_at_setup(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)
    with pytest.raises(SkillSetupError, match="pregrasp_shelf"):
        driver.setup(Pregrasp(params=PregraspParams(high="pregrasp_shelf")))


def test_params_from_yaml(tmp_path: Path) -> None:
    path = one_skill_tree(tmp_path, "pregrasp", "surface: low\ntimeout_s: 5.0")
    pregrasp = load_one_skill(path)
    assert isinstance(pregrasp, Pregrasp)
    assert pregrasp.params == PregraspParams(surface="low", timeout_s=5.0)
    assert_param_error(
        tmp_path,
        "pregrasp",
        "surface: medium",
        line=PARAMS_LINE,
        mentions="'auto', 'high' or 'low'",
    )
    error = assert_param_error(
        tmp_path,
        "pregrasp",
        "surface: low\nconfiguration: pregrasp_low",
        line=PARAMS_LINE + 1,
        mentions="unknown key 'configuration'",
    )
    assert "high" in error.choices and "low" in error.choices
