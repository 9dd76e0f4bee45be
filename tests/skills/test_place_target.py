"""``place_target`` on the simulated HSR: a free place beside the box, none off the
table, the moved footprint checked in the detection frame, a parent's reset."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import py_trees
import pytest
from py_trees.common import Status

from executive.trial.rig import Rig
from skills.detect import Detect, DetectParams
from skills.failure import FailureReason
from skills.keys import PLACE_TARGET, TARGET_POSE
from skills.place_target import PlaceTarget, PlaceTargetParams, footprint_problem
from skills.target import Target
from tests.skills.lifecycle import Call, LifecycleTracker
from tests.skills.robot_rig import (
    GRASPABLE,
    PARAMS_LINE,
    SkillDriver,
    assert_fresh_failure,
    assert_param_error,
    load_one_skill,
    one_skill_tree,
    robot_motion,
)
from world.perception import OrientedBox
from world.wholebody.goals import BasePoseGoal, GoalState

#: Offsets are applied exactly (pure geometry) [m].
EXACT_M = 1e-9
#: A heading the base turns to for the rotated-offset case [rad].
TURNED_YAW_RAD = 0.5
#: The base reaches a pose goal within its default tolerance [m, rad].
BASE_TOLERANCE_M = 0.01
BASE_TOLERANCE_RAD = 0.02
#: "Still": nothing of the robot moves faster than this [m/s or rad/s].
STILL_SPEED = 0.01


def _detected(rig: Rig) -> tuple[SkillDriver, Target]:
    driver = SkillDriver(rig, seed=0, placement=GRASPABLE)
    detect = Detect(params=DetectParams(correction="extent"))
    assert driver.run_skill(detect) == Status.SUCCESS, detect.feedback_message
    picked = py_trees.blackboard.Blackboard.get("/" + TARGET_POSE)
    assert isinstance(picked, Target)
    return driver, picked


def _written() -> Target | None:
    if not py_trees.blackboard.Blackboard.exists("/" + PLACE_TARGET):
        return None
    value = py_trees.blackboard.Blackboard.get("/" + PLACE_TARGET)
    assert isinstance(value, Target)
    return value


def test_a_place_beside_the_box_is_free_and_written_in_one_tick(rig: Rig) -> None:
    driver, picked = _detected(rig)
    skill = PlaceTarget()
    tracker = LifecycleTracker(skill)
    driver.setup(skill)
    assert driver.tick(skill) == Status.SUCCESS, skill.feedback_message
    tracker.assert_valid()
    assert tracker.calls == [
        Call("setup"),
        Call("initialise"),
        Call("update", Status.SUCCESS),
        Call("terminate", Status.SUCCESS),
    ]
    placed = _written()
    assert placed is not None
    # The base faces +x: (forward, left) = (0, -0.15) is 0.15 m towards -y.
    expected = picked.position_world + np.array([0.0, -0.15, 0.0])
    np.testing.assert_allclose(placed.position_world, expected, atol=EXACT_M)
    assert placed.table_height_m == picked.table_height_m
    np.testing.assert_array_equal(placed.size_m, picked.size_m)
    assert picked.near_edge_world is not None and placed.near_edge_world is not None
    np.testing.assert_allclose(
        placed.near_edge_world - picked.near_edge_world, [0.0, -0.15, 0.0], atol=EXACT_M
    )
    assert "free surface" in skill.feedback_message
    assert rig.robot.server.goal is None, "place_target commands nothing"


def test_the_offset_turns_with_the_base(rig: Rig) -> None:
    driver, picked = _detected(rig)
    pose = rig.robot.hsr.base_pose()
    rig.robot.server.send_goal(
        BasePoseGoal(x_m=pose.x_m, y_m=pose.y_m, yaw_rad=TURNED_YAW_RAD)
    )
    while rig.robot.server.state is GoalState.ACTIVE:
        driver.advance(0.1)
    assert rig.robot.server.result is not None and rig.robot.server.result.succeeded
    yaw = rig.robot.hsr.base_pose().yaw_rad
    assert yaw == pytest.approx(TURNED_YAW_RAD, abs=BASE_TOLERANCE_RAD)
    skill = PlaceTarget(params=PlaceTargetParams(offset_m=(0.1, 0.05)))
    driver.setup(skill)
    assert driver.tick(skill) == Status.SUCCESS, skill.feedback_message
    placed = _written()
    assert placed is not None
    c, s = math.cos(yaw), math.sin(yaw)
    shift = np.array([0.1 * c - 0.05 * s, 0.1 * s + 0.05 * c, 0.0])
    np.testing.assert_allclose(
        placed.position_world, picked.position_world + shift, atol=EXACT_M
    )


@pytest.mark.parametrize(
    ("offset_m", "says"),
    [
        ((0.0, -0.9), "out of view"),  # 0.3 m past the table's side, out of view
        ((0.5, 0.0), "off its edge"),  # past the far edge: the floor is seen
    ],
)
def test_a_place_off_the_table_is_unreachable(
    rig: Rig, offset_m: tuple[float, float], says: str
) -> None:
    driver, _ = _detected(rig)
    skill = PlaceTarget(params=PlaceTargetParams(offset_m=offset_m))
    driver.setup(skill)
    assert driver.tick(skill) == Status.FAILURE
    failure = assert_fresh_failure(skill, driver.sim.time_s)
    assert failure.reason is FailureReason.UNREACHABLE
    assert says in failure.message
    assert _written() is None, "no place target for a place that is not there"


def test_a_footprint_on_an_object_is_not_free(rig: Rig) -> None:
    """The box's own footprint, not left out, is taken: the check sees the box."""
    _, picked = _detected(rig)
    assert picked.detection is not None and picked.frame is not None
    box = picked.detection.box
    far_away = OrientedBox(
        center_world=np.array([5.0, 5.0, 0.0]), size_m=np.array(box.size_m), yaw_rad=0.0
    )
    params = PlaceTargetParams()
    problem = footprint_problem(
        picked.frame, picked.detection.plane, box, far_away, params
    )
    assert problem is not None and "free surface" in problem
    # Left out as the object to be moved, the same footprint is no obstacle.
    shifted = OrientedBox(
        center_world=box.center_world + np.array([0.0, -0.15, 0.0]),
        size_m=np.array(box.size_m),
        yaw_rad=box.yaw_rad,
    )
    assert (
        footprint_problem(picked.frame, picked.detection.plane, shifted, box, params)
        is None
    )


def test_a_target_without_a_view_is_written_unchecked(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0, placement=GRASPABLE)
    py_trees.blackboard.Blackboard.set(
        "/" + TARGET_POSE,
        Target(
            position_world=np.array([0.6, 0.078, 0.775]),
            table_height_m=0.74,
            size_m=np.array([0.13, 0.10, 0.07]),
        ),
    )
    skill = PlaceTarget()
    driver.setup(skill)
    assert driver.tick(skill) == Status.SUCCESS
    assert "unchecked" in skill.feedback_message
    placed = _written()
    assert placed is not None
    np.testing.assert_allclose(placed.position_world, [0.6, -0.072, 0.775])


def test_reset_by_a_parent_leaves_the_robot_alone(rig: Rig) -> None:
    """Never RUNNING, so never preempted mid-goal; a parent's stop is harmless."""
    driver, _ = _detected(rig)
    skill = PlaceTarget()
    tracker = LifecycleTracker(skill)
    running = py_trees.behaviours.Running(name="after")
    root = py_trees.composites.Sequence(
        name="root", memory=True, children=[skill, running]
    )
    driver.setup(skill)
    # tick 1: root R, [S, R]
    driver.tick(root)
    assert [root.status, skill.status, running.status] == [
        Status.RUNNING,
        Status.SUCCESS,
        Status.RUNNING,
    ]
    # preempted: root I, [I, I]
    root.stop(Status.INVALID)
    assert [root.status, skill.status, running.status] == [Status.INVALID] * 3
    tracker.assert_valid()
    assert tracker.terminations() == [Status.SUCCESS, Status.INVALID]
    assert rig.robot.server.state is not GoalState.ACTIVE
    driver.advance(0.2)
    assert robot_motion(rig.robot).fastest < STILL_SPEED


def test_params_from_yaml(tmp_path: Path) -> None:
    path = one_skill_tree(tmp_path, "place_target", "offset_m: [0.05, 0.2]")
    skill = load_one_skill(path)
    assert isinstance(skill, PlaceTarget)
    assert skill.params == PlaceTargetParams(offset_m=(0.05, 0.2))
    assert_param_error(
        tmp_path,
        "place_target",
        "offset_m: [0.0, -0.15, 0.0]",
        line=PARAMS_LINE,
        mentions="offset_m",
    )
    assert_param_error(
        tmp_path,
        "place_target",
        "margin_m: 0.01\nmin_free_fraction: 0.0",
        line=PARAMS_LINE + 1,  # the line of the key the check names
        mentions="min_free_fraction",
    )


def test_putting_it_back_where_it_was_is_free(rig: Rig) -> None:
    # The place is the pick-up point itself (a put-down recovery's choice): what
    # was seen there was the object, which will have been taken away.
    driver, picked = _detected(rig)
    skill = PlaceTarget(params=PlaceTargetParams(offset_m=(0.0, 0.0)))
    driver.setup(skill)
    assert driver.tick(skill) == Status.SUCCESS, skill.feedback_message
    placed = _written()
    assert placed is not None
    np.testing.assert_allclose(
        placed.position_world, picked.position_world, atol=EXACT_M
    )
