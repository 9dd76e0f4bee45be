"""The phases a robot skill runs through: server goals, gripper actions, checks.

A :class:`Step` starts something on the robot and is then polled once per tick
until it is done or failed; it never blocks. :class:`skills.sequenced.SequencedSkill`
runs a list of them. Goals are built when the step starts, from what the robot
senses then (``make_goal`` is called at that moment, not when the list is made).
"""

from __future__ import annotations

import abc
from collections.abc import Callable
from dataclasses import dataclass

from skills.context import RobotHandles
from skills.failure import FailureReason
from skills.outcomes import failure_reason
from world.wholebody.goals import Goal, GoalState

__all__ = ("CheckStep", "GoalStep", "Step", "StepStatus", "WaitStep")


@dataclass(frozen=True, slots=True, kw_only=True)
class StepStatus:
    """A step's state after a poll.

    Attributes:
        done: the step finished well.
        failure: why it failed, or ``None``.
        message: the facts, one sentence (for a failure, the failure message).
    """

    done: bool = False
    failure: FailureReason | None = None
    message: str = ""

    @property
    def running(self) -> bool:
        """Neither done nor failed."""
        return not self.done and self.failure is None


RUNNING = StepStatus()


class Step(abc.ABC):
    """One phase of a skill.

    Contract: :meth:`start` issues commands and returns at once; :meth:`poll`
    reads sensors (and may issue commands), returns at once, and is called once
    per tick until it returns a status that is not running.

    Args:
        name: the phase name, for messages and feedback.
    """

    def __init__(self, name: str) -> None:
        self.name = name

    @abc.abstractmethod
    def start(self, robot: RobotHandles, now_s: float) -> None:
        """Begin the phase at sim time ``now_s`` [s]."""

    @abc.abstractmethod
    def poll(self, robot: RobotHandles, now_s: float) -> StepStatus:
        """Report progress at sim time ``now_s`` [s]."""


class GoalStep(Step):
    """Send one goal to the whole-body server and wait for its result.

    Args:
        name: the phase name.
        make_goal: builds the goal when the step starts.
    """

    def __init__(self, name: str, make_goal: Callable[[], Goal]) -> None:
        super().__init__(name)
        self._make_goal = make_goal

    def start(self, robot: RobotHandles, now_s: float) -> None:
        """Send the goal."""
        robot.server.send_goal(self._make_goal())

    def poll(self, robot: RobotHandles, now_s: float) -> StepStatus:
        """Done when the server reports success; failed with its mapped reason."""
        server = robot.server
        if server.state is GoalState.ACTIVE:
            return RUNNING
        result = server.result
        if result is None:
            return StepStatus(
                failure=FailureReason.CONTROLLER_ERROR,
                message=f"{self.name}: the server is idle without a result",
            )
        if result.succeeded:
            return StepStatus(done=True, message=f"{self.name}: {result.message}")
        return StepStatus(
            failure=failure_reason(result.outcome),
            message=f"{self.name}: {result.message}",
        )


class WaitStep(Step):
    """Issue a command, then wait until a condition holds or a time passes.

    Args:
        name: the phase name.
        command: issued when the step starts.
        until: done as soon as this holds (``None``: only the time counts).
        min_s: wait at least this long [s] before checking ``until``.
        max_s: done after this long [s] even if ``until`` never held.
    """

    def __init__(
        self,
        name: str,
        command: Callable[[], None],
        *,
        until: Callable[[], bool] | None = None,
        min_s: float = 0.0,
        max_s: float,
    ) -> None:
        super().__init__(name)
        self._command = command
        self._until = until
        self._min_s = min_s
        self._max_s = max_s
        self._start_s = 0.0

    def start(self, robot: RobotHandles, now_s: float) -> None:
        """Issue the command."""
        self._start_s = now_s
        self._command()

    def poll(self, robot: RobotHandles, now_s: float) -> StepStatus:
        """Done when ``until`` holds (after ``min_s``) or after ``max_s``."""
        elapsed = now_s - self._start_s
        if elapsed + 1e-9 >= self._max_s:
            return StepStatus(done=True, message=f"{self.name}: after {elapsed:.2f} s")
        if elapsed + 1e-9 >= self._min_s and self._until is not None and self._until():
            return StepStatus(done=True, message=f"{self.name}: after {elapsed:.2f} s")
        return RUNNING


class CheckStep(Step):
    """Check what the robot senses now; fail with a reason when it is wrong.

    Args:
        name: the phase name.
        check: returns ``None`` when all is well, else the failure message.
        reason: the failure reason when the check fails.
    """

    def __init__(
        self, name: str, check: Callable[[], str | None], reason: FailureReason
    ) -> None:
        super().__init__(name)
        self._check = check
        self._reason = reason

    def start(self, robot: RobotHandles, now_s: float) -> None:
        """Nothing to start."""

    def poll(self, robot: RobotHandles, now_s: float) -> StepStatus:
        """Run the check once."""
        problem = self._check()
        if problem is None:
            return StepStatus(done=True, message=f"{self.name}: ok")
        return StepStatus(failure=self._reason, message=f"{self.name}: {problem}")
