"""How the whole-body server's outcomes become the skills' failure reasons."""

from __future__ import annotations

from types import MappingProxyType

from skills.failure import FailureReason
from world.wholebody.goals import MotionOutcome

__all__ = ("failure_reason",)

_REASONS = MappingProxyType(
    {
        MotionOutcome.COLLISION: FailureReason.COLLISION,
        MotionOutcome.TIMEOUT: FailureReason.TIMEOUT,
        MotionOutcome.TRACKING_ERROR: FailureReason.TRACKING_ERROR,
        MotionOutcome.JOINT_LIMIT: FailureReason.JOINT_LIMIT,
        MotionOutcome.UNREACHABLE: FailureReason.UNREACHABLE,
        MotionOutcome.PREEMPTED: FailureReason.CONTROLLER_ERROR,
    }
)


def failure_reason(outcome: MotionOutcome) -> FailureReason:
    """The failure reason a skill reports for a goal that did not succeed.

    Args:
        outcome: the server's outcome (anything but ``SUCCEEDED``).

    Returns:
        The matching reason; a preemption the skill did not ask for is a
        controller error.

    Raises:
        ValueError: ``outcome`` is ``SUCCEEDED``.
    """
    if outcome is MotionOutcome.SUCCEEDED:
        raise ValueError("a succeeded goal has no failure reason")
    return _REASONS[outcome]
