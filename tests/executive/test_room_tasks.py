"""The room tasks' trees and criteria: fetch.yaml, tidy_table.yaml, fetched, tidied."""

from __future__ import annotations

from pathlib import Path

import pytest
from py_trees.common import Status

from common import REPO_ROOT
from executive.errors import TreeValueError
from executive.trees.loader import load_tree
from executive.trees.nodes.failed_with import FailedWith
from executive.trees.registry import default_registry
from executive.trees.success import (
    Fetched,
    ObjectOutcome,
    Thresholds,
    Tidied,
    TrialFacts,
)
from skills.failure import Failure, FailureReason
from skills.keys import FAILURE

TASKS = REPO_ROOT / "configs" / "tasks"
T = Thresholds()


def _facts(
    *objects: ObjectOutcome, base_contacts: int = 0, force: float = 0.0
) -> TrialFacts:
    return TrialFacts(
        max_table_force_N=force,
        held_at_end=False,
        ever_held=True,
        slipped=False,
        finger_contact_at_end=False,
        on_table=False,
        up_z=1.0,
        moved_m=1.0,
        objects=objects,
        base_contacts=base_contacts,
    )


def _obj(
    body: str, start: str | None, end: str | None, *, up: float = 1.0, had: bool = True
) -> ObjectOutcome:
    return ObjectOutcome(
        body=body, start_surface=start, end_surface=end, up_z=up, ever_held=had
    )


def test_fetched_wants_the_trial_object_upright_on_the_surface() -> None:
    fetched = Fetched(to="counter")
    assert fetched.reason(_facts(_obj("mug", "table", "counter")), T) is None
    # Only the trial's object (the first) counts.
    assert (
        fetched.reason(
            _facts(_obj("mug", "table", "counter"), _obj("cup", "table", "floor")), T
        )
        is None
    )
    assert (
        fetched.reason(_facts(_obj("mug", "table", "counter", up=0.5)), T)
        == "knocked_over"
    )
    assert (
        fetched.reason(_facts(_obj("mug", "table", "table", had=False)), T)
        == "not_grasped"
    )
    assert fetched.reason(_facts(_obj("mug", "table", None)), T) == "not_placed"
    assert fetched.reason(_facts(_obj("mug", "table", "floor")), T) == "slip"
    assert fetched.reason(_facts(_obj("mug", "table", "table")), T) == "not_placed"
    # The base touching anything fails the trial; a strong collision first.
    assert (
        fetched.reason(_facts(_obj("mug", "t", "counter"), base_contacts=1), T)
        == "navigation_collision"
    )
    assert (
        fetched.reason(
            _facts(_obj("mug", "t", "counter"), base_contacts=1, force=50.0), T
        )
        == "collision"
    )


def test_tidied_wants_every_object_of_the_surface_moved() -> None:
    tidied = Tidied(source="coffee_table", to="side_table")
    done = _facts(
        _obj("mug", "coffee_table", "side_table"),
        _obj("cup", "coffee_table", "side_table"),
        _obj("bowl", "counter", "counter"),  # not on the table to clear
    )
    assert tidied.reason(done, T) is None
    assert tidied.moved(done, T) == (2, 2)
    part = _facts(
        _obj("mug", "coffee_table", "side_table"),
        _obj("cup", "coffee_table", "coffee_table", had=False),
    )
    assert tidied.reason(part, T) == "not_grasped"
    assert tidied.moved(part, T) == (1, 2)
    assert (
        tidied.reason(_facts(_obj("mug", "side_table", "side_table")), T)
        == "not_placed"
    )


def test_the_shipped_room_trees_load_with_their_criteria() -> None:
    registry = default_registry()
    fetch = load_tree(TASKS / "fetch.yaml", registry=registry)
    assert isinstance(fetch.success, Fetched) and fetch.success.to == "counter"
    other = load_tree(
        TASKS / "fetch.yaml", registry=registry, args={"to": "dining_table"}
    )
    assert isinstance(other.success, Fetched) and other.success.to == "dining_table"
    tidy = load_tree(TASKS / "tidy_table.yaml", registry=registry)
    assert isinstance(tidy.success, Tidied)
    assert (tidy.success.source, tidy.success.to) == ("coffee_table", "side_table")


@pytest.mark.parametrize(
    ("success", "mentions"),
    [
        ("{fetched: {}}", "needs exactly the settings ['to']"),
        ("{tidied: {to: a}}", "needs exactly the settings ['from', 'to']"),
        ("{fetched: {to: a, from: b}}", "needs exactly"),
        ("{fetched: {to: 3}}", "must be a surface name"),
        ("{lifted: {to: a}}", "unknown success criterion"),
    ],
)
def test_bad_room_criteria_name_the_line(
    tmp_path: Path, success: str, mentions: str
) -> None:
    path = tmp_path / "t.yaml"
    path.write_text(f"name: t\nsuccess: {success}\nroot: {{skill: move_to}}\n")
    with pytest.raises(TreeValueError) as info:
        load_tree(path, registry=default_registry())
    assert mentions in str(info.value)
    assert info.value.line == 2


def test_failed_with_node_asks_where_the_failure_came_from() -> None:
    import py_trees

    node = FailedWith("clear", (FailureReason.NOT_DETECTED,), node="find_nearest")
    node.setup()
    for where, expected in (
        ("tidy/each_object/one_object/move_one/find_nearest", Status.SUCCESS),
        ("tidy/each_object/one_object/move_one/pick_up/pick/detect", Status.FAILURE),
    ):
        py_trees.blackboard.Blackboard.set(
            "/" + FAILURE,
            Failure(
                reason=FailureReason.NOT_DETECTED,
                node=where,
                sim_time_s=1.0,
                message="m",
            ),
        )
        node.tick_once()
        assert node.status == expected, where
