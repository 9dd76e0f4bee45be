"""``object_held`` on the simulated HSR: true with the box in hand, else a slip."""

from __future__ import annotations

from pathlib import Path

import py_trees
import pytest
from py_trees.common import Status

from executive.trial.rig import Rig
from skills.failure import FailureReason
from skills.keys import GRASP_WIDTH
from skills.object_held import ObjectHeld, ObjectHeldParams
from skills.retreat import Retreat
from tests.skills.lifecycle import LifecycleTracker
from tests.skills.robot_rig import (
    EMPTY_TABLE,
    GRASPABLE,
    PARAMS_LINE,
    SkillDriver,
    assert_fresh_failure,
    assert_left_safe,
    assert_param_error,
    load_one_skill,
    one_skill_tree,
    pick_up,
)

#: How long the open gripper is given to let the box go [s] (it opens in < 1 s).
RELEASE_S = 1.5


def _grasp_width(value: float) -> None:
    py_trees.blackboard.Blackboard.set("/" + GRASP_WIDTH, value)


def _check(driver: SkillDriver, held: ObjectHeld) -> Status:
    status = driver.tick(held)
    assert status in (Status.SUCCESS, Status.FAILURE), "a condition never runs"
    return status


def test_lifecycle(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0, placement=EMPTY_TABLE)
    held = ObjectHeld()
    tracker = LifecycleTracker(held)
    driver.setup(held)
    assert _check(driver, held) == Status.FAILURE
    held.stop(Status.INVALID)  # a parent resets it
    assert _check(driver, held) == Status.FAILURE
    tracker.assert_valid()
    assert tracker.count("setup") == 1
    assert tracker.count("initialise") == 2
    assert tracker.count("update") == 2
    assert tracker.terminations() == [Status.FAILURE, Status.INVALID, Status.FAILURE]


def test_holds_after_a_pick_up_then_slips_when_released(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0, placement=GRASPABLE)
    pick_up(driver)
    assert driver.run_skill(Retreat()) == Status.SUCCESS
    assert rig.referee.object_held(), "ground truth: the box must be in hand"
    held = ObjectHeld()
    driver.setup(held)
    assert _check(driver, held) == Status.SUCCESS
    assert held.failure is None
    assert held.feedback_message == "holds"

    # The opening shrank since the grip settled: the box slid out of the pads.
    settled = py_trees.blackboard.Blackboard.get("/" + GRASP_WIDTH)
    _grasp_width(rig.robot.hsr.gripper_width_m() + 2 * held.params.max_closing_m)
    assert _check(driver, held) == Status.FAILURE
    failure = assert_fresh_failure(held, driver.sim.time_s)
    assert failure.reason is FailureReason.SLIP
    assert "narrower than when the grip settled" in failure.message
    _grasp_width(settled)
    assert _check(driver, held) == Status.SUCCESS

    # Released: the box falls, nothing presses on the fingers.
    rig.robot.hsr.open_gripper()
    driver.advance(RELEASE_S)
    assert not rig.referee.object_held()
    assert _check(driver, held) == Status.FAILURE
    failure = assert_fresh_failure(held, driver.sim.time_s)
    assert failure.reason is FailureReason.SLIP
    assert failure.message.startswith("finger forces")


def test_a_closed_empty_gripper_is_a_slip(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0, placement=EMPTY_TABLE)
    rig.robot.hsr.grasp()
    driver.advance(RELEASE_S)
    held = ObjectHeld()
    driver.setup(held)
    assert _check(driver, held) == Status.FAILURE
    failure = assert_fresh_failure(held, driver.sim.time_s)
    assert failure.reason is FailureReason.SLIP
    assert failure.message.startswith("gripper closed to")


def test_stopped_it_commands_nothing(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0, placement=EMPTY_TABLE)
    held = ObjectHeld()
    driver.setup(held)
    width = rig.robot.hsr.gripper_width_m()
    _check(driver, held)
    held.stop(Status.INVALID)
    assert held.status == Status.INVALID
    assert_left_safe(driver, had_server_goal=False)
    assert rig.robot.hsr.gripper_width_m() == pytest.approx(width, abs=1e-3)


def test_params_from_yaml(tmp_path: Path) -> None:
    path = one_skill_tree(tmp_path, "object_held", "min_contact_N: 0.5")
    held = load_one_skill(path)
    assert isinstance(held, ObjectHeld)
    assert held.params == ObjectHeldParams(min_contact_N=0.5)
    error = assert_param_error(
        tmp_path,
        "object_held",
        "min_force_N: 0.5",
        line=PARAMS_LINE,
        mentions="unknown key 'min_force_N'",
    )
    assert "min_contact_N" in error.choices
