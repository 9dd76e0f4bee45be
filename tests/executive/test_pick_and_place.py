"""configs/tasks/pick_and_place.yaml end to end on the simulated HSR.

The default suite runs the mug on the dining table (success) and a dropped
shampoo bottle (``knocked_over``); the slow set runs more objects on both tables.
Each trial is judged by the referee (``success: placed``: released, upright, on
the table, moved), and the robot's own verdict must agree with it.
"""

from __future__ import annotations

import json

import pytest

from common import REPO_ROOT
from executive.trees.loader import load_tree
from executive.trees.registry import default_registry
from executive.trial import TrialRecord, TrialRequest, run_trial
from executive.trial.judge import outcome_class

PICK_AND_PLACE = REPO_ROOT / "configs" / "tasks" / "pick_and_place.yaml"
#: The place point is 0.15 m to the side of the pick-up point: the object moves
#: that far, within the grasp's and the placement's slack [m].
PLACE_OFFSET_M = 0.15
MOVED_TOLERANCE_M = 0.03
#: A pick-and-place takes 45-70 s of sim time (pick-up 20-35 s, carry 10 s,
#: place 10 s, retreat 6-10 s); the budget is 120 s.
MAX_SIM_S = 100.0
#: Cases measured as successes, for the slow set (the sweep of docs/skills.md, with
#: toy and salt box re-picked after the seed split moved their placements).
SLOW_CASES = (
    ("dining_table", "cookies_box", 0),
    ("dining_table", "coffee_cup", 1),
    ("dining_table", "shampoo_bottle", 1),
    ("dining_table", "toy", 1),
    ("dining_table", "salt_box", 0),
    ("coffee_table", "mug", 0),
    ("coffee_table", "noodle_box", 1),
    ("coffee_table", "cup", 2),
    ("coffee_table", "salt_box", 0),
    pytest.param(
        "coffee_table",
        "cookies_box",
        0,
        marks=pytest.mark.xfail(
            strict=True,
            reason="the baseline grasp's insert pushes the cookies box: the "
            "wrist-force safety stop of f8e04f7 (the sensing issue) trips at 8.1 N "
            "(limit 8.0 N); "
            "it passed at 8dcf611, before that stop (table1_approaches's box-centre "
            "grasp takes the cookies box)",
        ),
    ),
)


def _trial(scene: str, obj: str, seed: int, **args: object) -> TrialRecord:
    request = TrialRequest(
        task=PICK_AND_PLACE,
        scene=scene,
        object=obj,
        seed=seed,
        args=TrialRequest.pairs(args),
    )
    return run_trial(request)


def _assert_placed(record: TrialRecord) -> None:
    assert record.status == "success", record.failure
    assert record.failure is None
    assert record.referee.success, record.referee
    assert not record.referee.held_at_end
    moved = record.referee.object_moved_m
    assert moved == pytest.approx(PLACE_OFFSET_M, abs=MOVED_TOLERANCE_M)
    assert record.sim_time_s < MAX_SIM_S
    json.dumps(record.to_json())


def test_the_tree_validates_with_the_placed_criterion() -> None:
    spec = load_tree(PICK_AND_PLACE, registry=default_registry())
    assert spec.success.name == "placed"
    assert spec.name == "pick_and_place"


def test_the_mug_is_placed_on_the_dining_table() -> None:
    record = _trial("dining_table", "mug", 3)
    _assert_placed(record)
    assert record.tree == "pick_and_place"
    assert record.failures_seen == ()


def test_a_dropped_bottle_is_knocked_over_and_the_referee_agrees() -> None:
    record = _trial("dining_table", "shampoo_bottle", 2, release_height_m=0.15)
    assert record.status == "failure"
    failure = record.failure
    assert failure is not None
    assert failure.reason == "knocked_over", failure
    assert failure.node == "pick_and_place/place"
    assert record.referee.reason == "knocked_over", record.referee
    assert outcome_class(failure.reason) == "knocked_over"


def test_an_object_lost_while_carried_is_a_slip_for_both() -> None:
    # The pringles can turns between the fingers on the way to the place and slides
    # out of the closed gripper: the robot sees it before releasing, and the referee
    # sees it leave fingers that were not opening.
    record = _trial("dining_table", "pringles_can", 2)
    failure = record.failure
    assert failure is not None
    assert failure.reason == "slip", failure
    assert record.referee.reason == "slip", record.referee


@pytest.mark.slow
@pytest.mark.parametrize(("scene", "obj", "seed"), SLOW_CASES)
def test_more_objects_are_placed_on_both_tables(
    scene: str, obj: str, seed: int
) -> None:
    _assert_placed(_trial(scene, obj, seed))
