"""``grasp`` on the simulated HSR: picks the box up, misses on nothing, preempts."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import py_trees
import pytest
from py_trees.common import Status

from common import REPO_ROOT
from executive.trial.rig import Rig
from primitives import PrimitiveLibrary
from skills.align import Align
from skills.detect import Detect
from skills.errors import SkillSetupError
from skills.failure import FailureReason
from skills.grasp import Grasp, GraspParams
from skills.keys import GRASP_WIDTH
from skills.pregrasp import Pregrasp
from skills.target import Target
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
    preempt_while_moving,
    set_target,
)

#: The noodle box is 0.10 m across the fingers (configs/objects/noodle_box.yaml);
#: the pads sink into it by a few millimetres under the grip force [m].
BOX_ACROSS_M = 0.10
PAD_SINK_M = 0.01
#: The phases of a grasp, in order (skills/grasp.py).
PHASES = ["open", "approach", "insert", "close", "verify grip"]


def _ready_to_grasp(driver: SkillDriver) -> None:
    for skill in (Detect(), Align(), Pregrasp()):
        assert driver.run_skill(skill) == Status.SUCCESS, skill.feedback_message


def _nothing_there() -> Target:
    """A target ahead of the shoulder on the empty dining table."""
    return Target(
        position_world=np.array([0.60, 0.078, 0.775]),
        table_height_m=0.74,
        size_m=np.array([0.13, 0.10, 0.07]),
    )


def test_lifecycle(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0, placement=EMPTY_TABLE)
    set_target(_nothing_there())
    assert driver.run_skill(Pregrasp()) == Status.SUCCESS
    grasp = Grasp()
    tracker = LifecycleTracker(grasp)
    driver.setup(grasp)
    assert driver.run(grasp, max_s=30.0) == Status.FAILURE
    assert driver.tick_n(grasp, 5) == Status.RUNNING  # entered again: opens
    grasp.stop(Status.INVALID)
    tracker.assert_valid()
    assert tracker.count("setup") == 1
    assert tracker.count("initialise") == 2
    assert tracker.terminations() == [Status.FAILURE, Status.INVALID]


def test_picks_up_the_box(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0, placement=GRASPABLE)
    _ready_to_grasp(driver)
    grasp = Grasp()
    driver.setup(grasp)
    assert driver.phases(grasp, max_s=30.0) == PHASES
    assert grasp.status == Status.SUCCESS, grasp.feedback_message
    assert grasp.failure is None
    width = py_trees.blackboard.Blackboard.get("/" + GRASP_WIDTH)
    assert width == pytest.approx(rig.robot.hsr.gripper_width_m(), abs=1e-3)
    assert BOX_ACROSS_M - PAD_SINK_M < width < BOX_ACROSS_M + PAD_SINK_M
    # Ground truth, for judging the test only: the box is between both fingers.
    contacts = rig.referee.object_contacts()
    assert contacts.left_finger and contacts.right_finger


def test_closing_on_nothing_is_a_missed_grasp(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0, placement=EMPTY_TABLE)
    set_target(_nothing_there())
    assert driver.run_skill(Pregrasp()) == Status.SUCCESS
    grasp = Grasp()
    driver.setup(grasp)
    assert driver.phases(grasp, max_s=30.0) == PHASES
    assert grasp.status == Status.FAILURE
    failure = assert_fresh_failure(grasp, driver.sim.time_s)
    assert failure.reason is FailureReason.MISSED_GRASP
    assert failure.message.startswith("verify grip: gripper closed to")
    assert rig.robot.hsr.gripper_width_m() < grasp.params.min_width_m
    assert not py_trees.blackboard.Blackboard.exists("/" + GRASP_WIDTH)


@pytest.mark.parametrize(
    ("position", "use_base", "by"),
    [
        ((1.20, 0.078, 0.775), False, "the arm alone"),  # 0.4 m beyond the arm
        ((0.60, 0.078, 1.60), True, "the base"),  # above the lift's reach
    ],
)
def test_a_target_out_of_reach_is_unreachable_before_moving(
    rig: Rig, position: tuple[float, float, float], use_base: bool, by: str
) -> None:
    driver = SkillDriver(rig, seed=0, placement=EMPTY_TABLE)
    set_target(dataclasses.replace(_nothing_there(), position_world=np.array(position)))
    assert driver.run_skill(Pregrasp()) == Status.SUCCESS
    arm = rig.robot.hsr.joint_positions()
    grasp = Grasp(params=GraspParams(use_base=use_base))
    driver.setup(grasp)
    assert driver.phases(grasp, max_s=30.0) == ["open", "approach"]
    failure = assert_fresh_failure(grasp, driver.sim.time_s)
    assert failure.reason is FailureReason.UNREACHABLE
    assert failure.message.startswith("approach: ")
    assert f"not reachable with {by}" in failure.message
    # Refused by the reach check, not found out by running into it.
    np.testing.assert_allclose(rig.robot.hsr.joint_positions(), arm, atol=0.01)


def test_no_primitive_for_the_context_fails_typed(rig: Rig, tmp_path: Path) -> None:
    library = tmp_path / "library.yaml"
    primitive = REPO_ROOT / "configs" / "primitives" / "sideways_grasp_dining.yaml"
    library.write_text(
        "schema_version: 1\n"
        f"primitives:\n  shelf:\n    file: {primitive}\n"
        "skills:\n  grasp:\n"
        "    - primitive: shelf\n      when: {surface_height_m: {min: 1.5}}\n"
    )
    only_shelves = dataclasses.replace(
        rig.robot, library=PrimitiveLibrary.load(library)
    )
    driver = SkillDriver(rig, seed=0)
    driver.context = dataclasses.replace(driver.context, robot=only_shelves)
    set_target(_nothing_there())
    grasp = Grasp()
    assert driver.run_skill(grasp, max_s=1.0) == Status.FAILURE
    failure = assert_fresh_failure(grasp, driver.sim.time_s)
    assert failure.reason is FailureReason.NO_PRIMITIVE
    assert failure.message.startswith("choose primitive: ")
    assert rig.robot.server.goal is None, "nothing was commanded"


def test_preempted_during_the_approach_leaves_the_robot_safe(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0, placement=EMPTY_TABLE)
    set_target(_nothing_there())
    assert driver.run_skill(Pregrasp()) == Status.SUCCESS
    grasp = Grasp()
    driver.setup(grasp)
    while grasp.phase != "approach":
        assert driver.tick(grasp) == Status.RUNNING
    preempt_while_moving(driver, grasp)
    assert_left_safe(driver, had_server_goal=True)


def test_a_named_primitive_must_exist(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)
    driver.setup(Grasp(params=GraspParams(primitive="grasp_coffee")))
    with pytest.raises(SkillSetupError, match="grasp_dining"):
        driver.setup(Grasp(params=GraspParams(primitive="grasp_shelf")))


def test_params_from_yaml(tmp_path: Path) -> None:
    path = one_skill_tree(tmp_path, "grasp", "primitive: grasp_dining\nuse_base: false")
    grasp = load_one_skill(path)
    assert isinstance(grasp, Grasp)
    assert grasp.params == GraspParams(primitive="grasp_dining", use_base=False)
    assert_param_error(
        tmp_path,
        "grasp",
        "approach_offset_m: far",
        line=PARAMS_LINE,
        mentions="approach_offset_m",
    )
    error = assert_param_error(
        tmp_path,
        "grasp",
        "effort_N: 8.0\nforce_N: 8.0",
        line=PARAMS_LINE + 1,
        mentions="unknown key 'force_N'",
    )
    assert "effort_N" in error.choices
