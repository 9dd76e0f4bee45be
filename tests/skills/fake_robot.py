"""A fake whole-body server and HSR for step and sequenced-skill unit tests."""

from __future__ import annotations

from typing import Any, cast

from skills.context import RobotHandles
from world.wholebody.goals import Goal, GoalState, MotionOutcome, MotionResult


class FakeServer:
    """The client side of the whole-body server: goals in, a settable result out."""

    def __init__(self) -> None:
        self.state = GoalState.IDLE
        self.result: MotionResult | None = None
        self.goals: list[Goal] = []
        self.cancels = 0

    def send_goal(self, goal: Goal) -> None:
        self.goals.append(goal)
        self.state = GoalState.ACTIVE
        self.result = None

    def cancel(self) -> None:
        self.cancels += 1
        if self.state is GoalState.ACTIVE:
            self.finish(MotionOutcome.PREEMPTED, "cancelled by the client")

    def finish(self, outcome: MotionOutcome, message: str) -> None:
        self.state = GoalState.DONE
        self.result = MotionResult(
            outcome=outcome, message=message, time_s=0.0, error_m=0.0, base_travel_m=0.0
        )


class FakeHSR:
    """Counts safety holds."""

    def __init__(self) -> None:
        self.holds = 0

    def hold(self) -> None:
        self.holds += 1


def fake_robot(server: FakeServer | None = None) -> RobotHandles:
    """Robot handles with a fake server and HSR (the other handles unused)."""
    nothing = cast(Any, None)
    return RobotHandles(
        hsr=cast(Any, FakeHSR()),
        server=cast(Any, server or FakeServer()),
        perception=nothing,
        library=nothing,
        kinematics=nothing,
    )
