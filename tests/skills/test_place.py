"""``place`` on the simulated HSR: sets the box down standing, sees a dropped bottle
lying, finds an empty hand before opening it, preempts safely while carrying."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import py_trees
import pytest
from py_trees.common import Status

from executive.trial.rig import Rig, cached_rig
from skills.align import Align
from skills.detect import Detect, DetectParams
from skills.errors import SkillSetupError
from skills.failure import FailureReason
from skills.grasp import Grasp
from skills.keys import PLACE_TARGET
from skills.place import Place, PlaceParams, standing_problem
from skills.place_target import PlaceTarget
from skills.pregrasp import Pregrasp, PregraspParams
from skills.retreat import Retreat
from skills.target import Target
from tests.skills.lifecycle import LifecycleTracker
from tests.skills.robot_rig import (
    EMPTY_TABLE,
    GRASPABLE,
    PARAMS_LINE,
    SCENE,
    SkillDriver,
    assert_fresh_failure,
    assert_left_safe,
    assert_param_error,
    load_one_skill,
    one_skill_tree,
    preempt_while_moving,
)
from world.perception import NotDetected, NotDetectedReason, OrientedBox, Plane
from world.perception.segmentation import ObjectCandidate, Segmentation

#: The phases of a place that sets the object down (skills/place.py).
PHASES = [
    "approach",
    "lower",
    "still held",
    "release",
    "withdraw",
    "look",
    "verify standing",
]
#: A place from a height adds the hand's way back down before looking.
DROP_PHASES = [*PHASES[:5], "hand down", *PHASES[5:]]
#: Set down, the object stands where it was put: its base within this of the
#: place point horizontally [m] (the grasp holds it within a few mm of where
#: the hand is, and the hand reaches the goal within 1 cm).
PLACED_WITHIN_M = 0.03
#: "Upright" for the referee's ground truth: the object's up axis within this of
#: vertical [deg] (executive/trial/judge.py judges placed with 20 deg too).
UPRIGHT_DEG = 20.0
#: A toppled bottle lies: its up axis more than this from vertical [deg].
TOPPLED_DEG = 60.0
#: The drop that topples the shampoo bottle (0.19 m tall, 0.065 x 0.04 m
#: footprint): released 0.15 m above the table it lands on its flank [m].
DROP_M = 0.15
#: The bottle: a tall object on a narrow footprint.
BOTTLE = "shampoo_bottle"


def _carry(driver: SkillDriver) -> Target:
    """Pick the object up and carry it to the place beside it; the place target."""
    skills = (
        Detect(params=DetectParams(correction="extent")),
        Align(),
        Pregrasp(),
        Grasp(),
        Retreat(),
        PlaceTarget(),
        Pregrasp(
            name="preplace",
            params=PregraspParams(high="preplace_high"),
            inputs={"target": PLACE_TARGET},
        ),
        Align(name="align_to_place", inputs={"target": PLACE_TARGET}),
    )
    for skill in skills:
        assert driver.run_skill(skill) == Status.SUCCESS, (
            f"{skill!r}: {skill.feedback_message}"
        )
    target = py_trees.blackboard.Blackboard.get("/" + PLACE_TARGET)
    assert isinstance(target, Target)
    return target


def _tilt_deg(rig: Rig) -> float:
    """Ground truth, for judging the test only: the object's tilt [deg]."""
    up = rig.referee.object_pose()[:3, 2]
    return math.degrees(math.acos(float(np.clip(up[2], -1.0, 1.0))))


def _empty_hand_place() -> Target:
    """A place ahead of the shoulder on the empty dining table."""
    return Target(
        position_world=np.array([0.60, 0.078, 0.775]),
        table_height_m=0.74,
        size_m=np.array([0.13, 0.10, 0.07]),
    )


def test_sets_the_box_down_standing_where_it_was_meant(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0, placement=GRASPABLE)
    target = _carry(driver)
    place = Place()
    tracker = LifecycleTracker(place)
    driver.setup(place)
    assert driver.phases(place, max_s=40.0) == PHASES
    assert place.status == Status.SUCCESS, place.feedback_message
    assert place.failure is None
    tracker.assert_valid()
    assert tracker.terminations() == [Status.SUCCESS]
    assert rig.robot.hsr.gripper_width_m() > 0.9 * place.params.open_width_m
    # Ground truth, for judging the test only: released, upright, on the table,
    # where the place target said.
    contacts = rig.referee.object_contacts()
    assert contacts.table and not (contacts.left_finger or contacts.right_finger)
    assert _tilt_deg(rig) < UPRIGHT_DEG
    # The place point is the box centre (correction "extent"); the referee's
    # position is the centre of the box's bottom: the same x, y.
    base = rig.referee.object_position_m()
    offset = float(np.linalg.norm(base[:2] - target.position_world[:2]))
    assert offset < PLACED_WITHIN_M


def test_a_dropped_bottle_is_seen_knocked_over() -> None:
    rig = cached_rig(SCENE, BOTTLE)
    driver = SkillDriver(rig, seed=3)
    _carry(driver)
    place = Place(params=PlaceParams(release_height_m=DROP_M))
    tracker = LifecycleTracker(place)
    driver.setup(place)
    assert driver.phases(place, max_s=40.0) == DROP_PHASES
    assert place.status == Status.FAILURE
    failure = assert_fresh_failure(place, driver.sim.time_s)
    assert failure.reason is FailureReason.KNOCKED_OVER
    assert failure.message.startswith("verify standing: ")
    tracker.assert_valid()
    assert tracker.terminations() == [Status.FAILURE]
    # Ground truth agrees: the bottle lies on the table.
    assert rig.referee.object_contacts().table
    assert _tilt_deg(rig) > TOPPLED_DEG


def test_an_empty_hand_is_a_slip_before_it_opens(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0, placement=EMPTY_TABLE)
    py_trees.blackboard.Blackboard.set("/" + PLACE_TARGET, _empty_hand_place())
    assert driver.run_skill(Pregrasp(inputs={"target": PLACE_TARGET})) == (
        Status.SUCCESS
    )
    width = rig.robot.hsr.gripper_width_m()
    place = Place()
    driver.setup(place)
    assert driver.phases(place, max_s=40.0) == PHASES[:3]
    failure = assert_fresh_failure(place, driver.sim.time_s)
    assert failure.reason is FailureReason.SLIP
    assert failure.message.startswith("still held: ")
    assert rig.robot.hsr.gripper_width_m() == pytest.approx(width, abs=0.005), (
        "the gripper was never told to open"
    )


def test_lifecycle_over_two_entries(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0, placement=EMPTY_TABLE)
    py_trees.blackboard.Blackboard.set("/" + PLACE_TARGET, _empty_hand_place())
    place = Place()
    tracker = LifecycleTracker(place)
    driver.setup(place)
    # From the folded arm the hand cannot follow the place primitive.
    assert driver.run(place, max_s=40.0) == Status.FAILURE
    assert place.failure is not None
    assert place.failure.reason is FailureReason.TRACKING_ERROR
    assert driver.tick_n(place, 5) == Status.RUNNING  # entered again
    place.stop(Status.INVALID)
    tracker.assert_valid()
    assert tracker.count("setup") == 1
    assert tracker.count("initialise") == 2
    assert tracker.terminations() == [Status.FAILURE, Status.INVALID]


def test_preempted_while_carrying_leaves_the_robot_safe_and_holding(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0, placement=GRASPABLE)
    _carry(driver)
    place = Place()
    driver.setup(place)
    assert driver.tick(place) == Status.RUNNING
    assert place.phase == "approach"
    preempt_while_moving(driver, place)
    assert_left_safe(driver, had_server_goal=True)
    # Ground truth: nothing was dropped.
    assert rig.referee.object_held()


# ------------------------------------------------ the standing check itself


def _candidate(center: tuple[float, float, float], size: tuple[float, ...]) -> object:
    box = OrientedBox(center_world=np.array(center), size_m=np.array(size), yaw_rad=0.0)
    points = np.array([center])
    return ObjectCandidate(
        points_world=points,
        rgb=np.zeros((1, 3), dtype=np.uint8),
        pixels_uv=np.zeros((1, 2), dtype=np.int32),
        centroid_world=points[0],
        box=box,
    )


def _seen(*candidates: object) -> Segmentation:
    plane = Plane(
        normal_world=np.array([0.0, 0.0, 1.0]), offset_m=0.74, n_inliers=100, rms_m=0.0
    )
    return Segmentation(
        plane=plane,
        support_mask=np.zeros((2, 2), dtype=bool),
        object_mask=np.zeros((2, 2), dtype=bool),
        candidates=tuple(candidates),  # type: ignore[arg-type]
    )


PICKED = np.array([0.13, 0.10, 0.07])
POINT = np.array([0.6, 0.0, 0.775])
CHECK = {"max_offset_m": 0.10, "size_tolerance": 0.25, "size_tolerance_m": 0.02}


@pytest.mark.parametrize(
    ("seen", "says"),
    [
        (_seen(_candidate((0.61, 0.0, 0.775), (0.13, 0.10, 0.07))), None),
        (_seen(), "nothing stands"),
        (_seen(_candidate((0.75, 0.0, 0.775), (0.13, 0.10, 0.07))), "0.150 m from"),
        # On its side: the height and the short side swap.
        (_seen(_candidate((0.6, 0.0, 0.79), (0.13, 0.07, 0.10))), "130 x 70 x 100"),
        # The nearest decides: the box stands, the hand further off does not count.
        (
            _seen(
                _candidate((0.45, 0.0, 0.8), (0.1, 0.1, 0.1)),
                _candidate((0.6, 0.01, 0.775), (0.12, 0.10, 0.07)),
            ),
            None,
        ),
    ],
)
def test_standing_problem(seen: Segmentation, says: str | None) -> None:
    problem = standing_problem(seen, POINT, PICKED, **CHECK)
    if says is None:
        assert problem is None
    else:
        assert problem is not None and says in problem


def test_a_mug_is_judged_by_its_height() -> None:
    # The tidy-up's mug, standing, its handle seen now and not when picked up.
    mug = np.array([0.082, 0.077, 0.084])
    standing = _seen(_candidate((0.6, 0.0, 0.8), (0.107, 0.077, 0.084)))
    assert standing_problem(standing, POINT, mug, **CHECK) is None
    # A mug whose height is gone (upside down in a bowl, crushed) still fails...
    low = _seen(_candidate((0.6, 0.0, 0.8), (0.082, 0.077, 0.04)))
    assert standing_problem(low, POINT, mug, **CHECK) is not None


def test_a_footprint_half_hidden_at_the_pick_up_does_not_count() -> None:
    # The kitchen's salt box, seen half hidden behind the noodle box when picked
    # up, then whole where it stands: its height tells it stands ...
    picked = np.array([0.049, 0.009, 0.140])
    whole = _seen(_candidate((0.6, 0.0, 0.81), (0.082, 0.049, 0.143)))
    assert standing_problem(whole, POINT, picked, **CHECK) is None
    # ... and lying on its long side, 55 mm high, it does not.
    lying = _seen(_candidate((0.6, 0.0, 0.77), (0.140, 0.090, 0.055)))
    problem = standing_problem(lying, POINT, picked, **CHECK)
    assert problem is not None and "140 x 90 x 55" in problem


def test_standing_problem_out_of_view() -> None:
    gone = NotDetected(
        reason=NotDetectedReason.NO_SUPPORT, message="no plane", time_s=0
    )
    problem = standing_problem(gone, POINT, PICKED, **CHECK)
    assert problem is not None and "not in view" in problem


# --------------------------------------------------------------- params


def test_a_named_primitive_must_exist(rig: Rig) -> None:
    driver = SkillDriver(rig, seed=0)
    driver.setup(Place(params=PlaceParams(primitive="grasp_dining")))
    with pytest.raises(SkillSetupError, match="grasp_dining"):
        driver.setup(Place(params=PlaceParams(primitive="place_shelf")))


def test_params_from_yaml(tmp_path: Path) -> None:
    path = one_skill_tree(tmp_path, "place", "release_height_m: 0.1\nabove_m: 0.05")
    place = load_one_skill(path)
    assert isinstance(place, Place)
    assert place.params == PlaceParams(release_height_m=0.1, above_m=0.05)
    assert_param_error(
        tmp_path, "place", "withdraw_m: far", line=PARAMS_LINE, mentions="withdraw_m"
    )
    assert_param_error(
        tmp_path,
        "place",
        "release_height_m: -0.1",
        line=PARAMS_LINE,
        mentions="release_height_m",
    )
