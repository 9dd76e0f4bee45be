"""Conditions answer in one tick: SUCCESS, or FAILURE with their reason."""

from __future__ import annotations

import pytest
from py_trees.common import Status

from skills import Condition, FailureReason
from tests.skills.fakes import FakeClock, make_context
from tests.skills.lifecycle import LifecycleTracker


class Held(Condition):
    REASON = FailureReason.SLIP
    opening_m = 0.03

    def holds(self) -> bool:
        return self.opening_m > 0.005

    def explain(self) -> str:
        return f"gripper opening {self.opening_m} m <= 0.005 m"


def test_condition_success_and_typed_failure() -> None:
    cond = Held(name="object_held")
    tracker = LifecycleTracker(cond)
    cond.setup(context=make_context(FakeClock(3.0)))
    cond.tick_once()
    assert cond.status == Status.SUCCESS
    cond.opening_m = 0.001
    cond.tick_once()
    assert cond.status == Status.FAILURE
    assert cond.failure is not None
    assert cond.failure.reason == FailureReason.SLIP
    assert cond.failure.message == "gripper opening 0.001 m <= 0.005 m"
    assert cond.failure.sim_time_s == 3.0
    tracker.assert_valid()
    assert tracker.terminations() == [Status.SUCCESS, Status.FAILURE]


def test_default_reason_is_condition_failed() -> None:
    class Never(Condition):
        def holds(self) -> bool:
            return False

    cond = Never()
    cond.setup(context=make_context())
    cond.tick_once()
    assert cond.failure is not None
    assert cond.failure.reason == FailureReason.CONDITION_FAILED
    assert "does not hold" in cond.failure.message


def test_condition_may_not_override_update() -> None:
    with pytest.raises(TypeError, match="implements holds"):

        class Running(Condition):
            def holds(self) -> bool:
                return True

            def update(self) -> Status:
                return Status.RUNNING
