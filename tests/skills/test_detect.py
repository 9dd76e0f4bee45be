"""``detect`` on the simulated HSR: finds the box, fails on an empty table, preempts."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import py_trees
import pytest
from py_trees.common import Status

from executive.runner import SimClock
from executive.trial.rig import Rig
from skills.context import SkillContext
from skills.detect import Detect, DetectParams
from skills.errors import SkillSetupError
from skills.failure import FailureReason
from skills.keys import TARGET_POSE
from tests.skills.lifecycle import LifecycleTracker
from tests.skills.robot_rig import (
    EMPTY_TABLE,
    PARAMS_LINE,
    SkillDriver,
    assert_fresh_failure,
    assert_left_safe,
    assert_param_error,
    load_one_skill,
    one_skill_tree,
)
from world.perception import Perception

#: The dining table's top [m] (configs/scenes/dining_table.yaml) and its near edge,
#: x in the world [m].
TABLE_TOP_M = 0.74
NEAR_EDGE_X_M = 0.45
#: The noodle box (configs/objects/noodle_box.yaml): extents [m].
BOX_SIZE_M = (0.13, 0.10, 0.07)
#: Perception fits the plane from thousands of noise-free depth points: the height
#: is good to well under 1 cm (measured: < 1 mm) [m].
TABLE_HEIGHT_TOL_M = 0.01
#: The fitted box's extents and centre (``correction: extent``) [m]; measured
#: < 1 mm on this box, 1 cm is a pixel at 1 m plus the box's yaw.
EXTENT_TOL_M = 0.01
#: The eq. 8 centroid of the visible points lies between the near face and the
#: centre (measured 0.036-0.044 m short of it): the bound is half the box's depth,
#: plus a small allowance either side [m].
EQ8_SLACK_M = 0.01
#: The near-edge point seen from the start pose [m] (measured < 1 mm).
EDGE_TOL_M = 0.01


def _target_on_blackboard() -> bool:
    return bool(py_trees.blackboard.Blackboard.exists("/" + TARGET_POSE))


def test_lifecycle(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)
    detect = Detect()
    tracker = LifecycleTracker(detect)
    driver.setup(detect)
    assert driver.run(detect, max_s=10.0) == Status.SUCCESS
    # Entered again after SUCCESS, then preempted while looking.
    assert driver.tick(detect) == Status.RUNNING
    assert driver.tick(detect) == Status.RUNNING
    detect.stop(Status.INVALID)
    tracker.assert_valid()
    assert tracker.count("setup") == 1
    assert tracker.count("initialise") == 2
    assert tracker.terminations() == [Status.SUCCESS, Status.INVALID]


@pytest.mark.parametrize("seed", [0, 3])
def test_finds_the_box_with_the_visible_centroid(rig: Rig, seed: int) -> None:
    driver = SkillDriver(rig, seed=seed)
    centre = driver.object_position() + np.array([0.0, 0.0, BOX_SIZE_M[2] / 2])
    assert driver.run_skill(Detect()) == Status.SUCCESS
    target = driver.target()
    assert target.table_height_m == pytest.approx(TABLE_TOP_M, abs=TABLE_HEIGHT_TOL_M)
    np.testing.assert_allclose(target.size_m, BOX_SIZE_M, atol=EXTENT_TOL_M)
    # Eq. 8 (no correction): short of the centre towards the robot, never beyond.
    error = target.position_world - centre
    assert -BOX_SIZE_M[0] / 2 - EQ8_SLACK_M < error[0] < EQ8_SLACK_M
    assert abs(error[1]) < BOX_SIZE_M[1] / 2
    assert target.near_edge_world is not None
    assert target.near_edge_world[0] == pytest.approx(NEAR_EDGE_X_M, abs=EDGE_TOL_M)
    assert target.detection is not None and target.frame is not None
    assert not target.position_world.flags.writeable


def test_extent_correction_recovers_the_centre(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)
    centre = driver.object_position() + np.array([0.0, 0.0, BOX_SIZE_M[2] / 2])
    detect = Detect(params=DetectParams(correction="extent"))
    assert driver.run_skill(detect) == Status.SUCCESS
    np.testing.assert_allclose(
        driver.target().position_world, centre, atol=EXTENT_TOL_M
    )


def test_empty_table_is_not_detected(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0, placement=EMPTY_TABLE)
    tilts = (-0.45, -0.65)  # two tilts: perception of an empty table is costly
    detect = Detect(params=DetectParams(tilts_rad=tilts))
    assert driver.run_skill(detect) == Status.FAILURE
    failure = assert_fresh_failure(detect, driver.sim.time_s)
    assert failure.reason is FailureReason.NOT_DETECTED
    assert "at any of 2 head tilts" in failure.message
    # It looked at every tilt, each after the head settled.
    assert driver.sim.time_s >= len(tilts) * detect.params.settle_min_s
    tilt = rig.robot.hsr.joint_positions(("head_tilt_joint",))[0]
    assert tilt == pytest.approx(tilts[-1], abs=0.02)
    assert not _target_on_blackboard()


def test_preempted_while_looking_leaves_the_robot_safe(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)
    detect = Detect()
    driver.setup(detect)
    assert driver.tick_n(detect, 2) == Status.RUNNING
    detect.stop(Status.INVALID)
    assert detect.status == Status.INVALID
    assert detect.failure is None
    assert not _target_on_blackboard()
    assert_left_safe(driver, had_server_goal=False)
    # Entered again it starts from the first tilt and finds the box.
    assert driver.run(detect, max_s=10.0) == Status.SUCCESS


def test_naming_an_object_needs_an_appearance_model(rig: Rig) -> None:
    # The shipped rig's perception has the learned model; a robot without one
    # cannot be asked for an object by name.
    assert rig.robot.perception.appearance is not None
    blind = dataclasses.replace(rig.robot, perception=Perception())
    context = SkillContext(
        clock=SimClock(rig.sim), rng=np.random.default_rng(0), robot=blind
    )
    with pytest.raises(SkillSetupError, match="appearance model"):
        Detect(params=DetectParams(object="noodle_box")).setup(context=context)


def test_params_validate() -> None:
    with pytest.raises(ValueError, match="at least one tilt"):
        DetectParams(tilts_rad=())
    with pytest.raises(ValueError, match="settle_min_s <= settle_max_s"):
        DetectParams(settle_min_s=2.0, settle_max_s=1.0)
    for bad in (0.0, 1.5):
        with pytest.raises(ValueError, match="same_object_m"):
            DetectParams(same_object_m=bad)


def test_params_from_yaml(tmp_path: Path) -> None:
    path = one_skill_tree(tmp_path, "detect", "correction: extent\ntilts_rad: [-0.5]")
    detect = load_one_skill(path)
    assert isinstance(detect, Detect)
    assert detect.params == DetectParams(correction="extent", tilts_rad=(-0.5,))
    error = assert_param_error(
        tmp_path,
        "detect",
        "tilts_rad: [-0.5]\ntilt: 0.3",
        line=PARAMS_LINE + 1,
        mentions="unknown key 'tilt'",
    )
    assert "tilts_rad" in error.choices
    assert_param_error(
        tmp_path,
        "detect",
        "correction: median",
        line=PARAMS_LINE,
        mentions="correction",
    )


def test_an_object_on_another_surface_than_before_is_not_taken(rig: Rig) -> None:
    # A recovery looks again after an earlier detection: with same_surface_m, an
    # object found on a surface 30 cm away from the earlier one's is refused.
    import dataclasses

    driver = SkillDriver(rig, seed=0)
    assert driver.run_skill(Detect()) == Status.SUCCESS
    before = driver.target()
    moved = dataclasses.replace(before, table_height_m=before.table_height_m - 0.3)
    py_trees.blackboard.Blackboard.set("/" + TARGET_POSE, moved)
    strict = Detect(params=DetectParams(tilts_rad=(-0.45,), same_surface_m=0.05))
    assert driver.run_skill(strict) == Status.FAILURE
    failure = strict.failure
    assert failure is not None and failure.reason is FailureReason.NOT_DETECTED
    assert "not on the table at 0.44 m where it was" in failure.message
    # on the same surface it is taken again
    py_trees.blackboard.Blackboard.set("/" + TARGET_POSE, before)
    again = Detect(params=DetectParams(tilts_rad=(-0.45,), same_surface_m=0.05))
    assert driver.run_skill(again) == Status.SUCCESS


def test_looking_again_for_the_nearest_object_takes_only_one_near_the_old(
    rig: Rig,
) -> None:
    # A tidy-up's recovery looks again for the object nearest the one it was
    # picking (the old target chosen `nearest`): an object 0.3 m from where that
    # one was is another one, and is refused ...
    driver = SkillDriver(rig, seed=0)
    assert driver.run_skill(Detect(params=DetectParams(choose="nearest"))) == (
        Status.SUCCESS
    )
    before = driver.target()
    assert before.chosen == "nearest"
    gone = dataclasses.replace(
        before, position_world=before.position_world + np.array([0.0, 0.3, 0.0])
    )
    py_trees.blackboard.Blackboard.set("/" + TARGET_POSE, gone)
    again = Detect(params=DetectParams(tilts_rad=(-0.45,)))
    assert driver.run_skill(again) == Status.FAILURE
    failure = again.failure
    assert failure is not None and failure.reason is FailureReason.NOT_DETECTED
    assert "0.30 m from where the one picked at was" in failure.message
    # ... one 5 cm off (pushed by the fingers) is taken again.
    pushed = dataclasses.replace(
        before, position_world=before.position_world + np.array([0.05, 0.0, 0.0])
    )
    py_trees.blackboard.Blackboard.set("/" + TARGET_POSE, pushed)
    assert driver.run_skill(Detect(params=DetectParams(tilts_rad=(-0.45,)))) == (
        Status.SUCCESS
    )
    # A first look for the nearest object is not held to an old target.
    py_trees.blackboard.Blackboard.set("/" + TARGET_POSE, gone)
    first = Detect(params=DetectParams(choose="nearest", tilts_rad=(-0.45,)))
    assert driver.run_skill(first) == Status.SUCCESS


def test_an_object_cut_off_by_the_image_border_is_looked_at_again(rig: Rig) -> None:
    from world import ObjectPlacement

    # Far to the right at the dining table: from the start pose the first tilt's
    # view cuts the box at its right border, and the box fitted to what is left
    # is short across.
    aside = ObjectPlacement(x_from_near_edge_m=0.1, y_m=-0.3, yaw_rad=0.0)
    driver = SkillDriver(rig, seed=0, placement=aside)
    once = Detect(params=DetectParams(tilts_rad=(-0.45,)))  # recentre is off
    assert driver.run_skill(once) == Status.SUCCESS
    cut = driver.target().detection
    assert cut is not None and "right" in cut.cut_off
    assert cut.box.size_m[1] < BOX_SIZE_M[1] - 0.02  # the cut-off side is short
    assert "cut off at the right" in once.feedback_message

    driver = SkillDriver(rig, seed=0, placement=aside)
    again = Detect(params=DetectParams(tilts_rad=(-0.45,), recentre=True))
    assert driver.run_skill(again) == Status.SUCCESS
    seen = driver.target().detection
    assert seen is not None and seen.cut_off == ()
    np.testing.assert_allclose(seen.box.size_m, BOX_SIZE_M, atol=EXTENT_TOL_M)
    # It looked with the head turned right, and succeeds with the head back at
    # the sweep's tilt, where the arm's moves expect it.
    pan, tilt = rig.robot.hsr.joint_positions(("head_pan_joint", "head_tilt_joint"))
    assert pan == pytest.approx(0.0, abs=0.03)
    assert tilt == pytest.approx(-0.45, abs=0.03)
    assert "found" in again.feedback_message


#: The coffee table's near edge, x in the world [m] (configs/scenes/coffee_table.yaml:
#: centre 0.725, depth 0.55).
COFFEE_EDGE_X_M = 0.45


def test_an_edge_out_of_view_is_looked_for_with_the_head_down() -> None:
    from executive.trial.rig import cached_rig

    # At the coffee table the sweep's first tilt sees the object but not the
    # table's near edge: the top runs off the image's bottom.
    coffee = cached_rig("coffee_table", "noodle_box")
    driver = SkillDriver(coffee, seed=0)
    plain = Detect(params=DetectParams())
    assert driver.run_skill(plain) == Status.SUCCESS
    assert driver.target().near_edge_world is None
    driver = SkillDriver(coffee, seed=0)
    looking = Detect(params=DetectParams(find_edge=True))
    assert driver.run_skill(looking) == Status.SUCCESS
    edge = driver.target().near_edge_world
    assert edge is not None
    assert edge[0] == pytest.approx(COFFEE_EDGE_X_M, abs=EDGE_TOL_M)
    # The head is back at the sweep's tilt, where the arm's moves expect it.
    tilt = coffee.robot.hsr.joint_positions(("head_tilt_joint",))[0]
    assert tilt == pytest.approx(DetectParams().tilts_rad[0], abs=0.03)
