"""The LifecycleTracker itself: it accepts valid call orders and rejects bad ones."""

from __future__ import annotations

import py_trees
import pytest
from py_trees.common import Status

from tests.skills.lifecycle import Call, LifecycleTracker

R, S, F, INVALID = Status.RUNNING, Status.SUCCESS, Status.FAILURE, Status.INVALID


def _tracker(calls: list[Call]) -> LifecycleTracker:
    tracker = LifecycleTracker(py_trees.behaviours.Success(name="x"))
    tracker.calls = calls
    return tracker


SETUP = Call("setup")
INIT = Call("initialise")


def up(status: Status) -> Call:
    return Call("update", status)


def term(status: Status) -> Call:
    return Call("terminate", status)


@pytest.mark.parametrize(
    "calls",
    [
        [SETUP, INIT, up(S), term(S)],
        [SETUP, INIT, up(R), up(R), up(F), term(F)],
        [SETUP, INIT, up(R), term(INVALID)],
        [SETUP, INIT, up(S), term(S), term(INVALID), INIT, up(S), term(S)],
    ],
)
def test_valid_orders_pass(calls: list[Call]) -> None:
    _tracker(calls).assert_valid()


@pytest.mark.parametrize(
    ("calls", "message"),
    [
        ([INIT, up(S), term(S)], "setup must come first"),
        ([SETUP, SETUP, INIT, up(S), term(S)], "setup called 2 times"),
        ([SETUP, up(S), term(S)], "expected initialise"),
        ([SETUP, INIT, term(S)], "initialise without update"),
        ([SETUP, INIT, up(S), up(S), term(S)], "ticked again"),
        ([SETUP, INIT, up(R), term(S)], "only be stopped to INVALID"),
        ([SETUP, INIT, up(S), term(F)], "after update returned"),
        ([SETUP, INIT, up(R)], "never terminated"),
        ([SETUP, term(INVALID)], "outside an episode"),
    ],
)
def test_invalid_orders_fail(calls: list[Call], message: str) -> None:
    with pytest.raises(AssertionError, match=message):
        _tracker(calls).assert_valid()


def test_open_episode_allowed_on_request() -> None:
    _tracker([SETUP, INIT, up(R)]).assert_valid(allow_open=True)


def test_tracks_a_real_behaviour() -> None:
    node = py_trees.behaviours.StatusQueue(name="q", queue=[R, S], eventually=None)
    tracker = LifecycleTracker(node)
    node.setup()
    node.tick_once()
    node.tick_once()
    assert tracker.calls == [SETUP, INIT, up(R), up(S), term(S)]
    tracker.assert_valid()
