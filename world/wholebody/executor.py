"""``GoalExecutor``: the contract between the whole-body server and one goal kind.

The server (:mod:`world.wholebody.server`) owns the goal lifecycle: it starts a
goal, runs the safety stop every control period, cancels, ends a goal (holds the
robot, builds the :class:`~world.wholebody.goals.MotionResult`) and counts the
base's travel. What a goal *does* is its executor's: one module per goal kind
(``follow``, ``configuration``, ``base_pose``), each a subclass of
:class:`GoalExecutor`. An executor tells the server that its goal is over by
returning a :class:`Finish`; it never calls the server (and does not import it).
"""

from __future__ import annotations

import abc
import math
from dataclasses import dataclass
from typing import Generic, TypeVar

import numpy as np
from numpy.typing import NDArray

from world.wholebody.context import ExecutorContext
from world.wholebody.goals import FeedbackLog, MotionOutcome

__all__ = ("Finish", "GoalExecutor")

FloatArray = NDArray[np.float64]

GoalT = TypeVar("GoalT")


@dataclass(frozen=True, slots=True, kw_only=True)
class Finish:
    """An executor's verdict: the goal is over.

    Attributes:
        outcome: the typed reason.
        message: the measured facts, one sentence.
        error_m: the final error of the goal [m, or rad for joint goals].
    """

    outcome: MotionOutcome
    message: str
    error_m: float


class GoalExecutor(abc.ABC, Generic[GoalT]):
    """Carries out one goal of one kind, one control period at a time.

    Contract (what the server relies on, and a subclass must guarantee):

    * The server builds a fresh executor for every goal, so all of a goal's state
      lives on its executor. ``__init__`` only validates the goal and configures:
      it neither senses nor commands, and raising there leaves the server as it
      was.
    * :meth:`start` runs once, in the control period the goal is sent; then
      :meth:`step` runs once per control period. Each returns a :class:`Finish` to
      end the goal, or ``None`` to keep going; after a :class:`Finish` the server
      calls neither again. :meth:`start` may end the goal at once (an unreachable
      goal, a target outside the joint limits), before the robot moves.
    * Both sense and command only through ``context.hsr``; they never step the
      sim, sleep or read the wall clock, and never hold the robot or build a
      result themselves: on a :class:`Finish` the server does.
    * Each :meth:`step` appends one period to ``feedback`` (the goal's
      :class:`~world.wholebody.goals.FeedbackLog`, which the server owns and
      only reads); :meth:`_feedback` logs it.
    * :attr:`error_m` is the goal's latest error (``inf`` until measured): the
      server reports it when it ends the goal itself, on a cancel or a safety
      stop, which may come between any two steps.

    Args:
        context: the robot, its model and the control settings.
        goal: the goal to carry out.
        feedback: the goal's feedback history, to append to.
    """

    def __init__(
        self,
        context: ExecutorContext,
        goal: GoalT,
        feedback: FeedbackLog,
    ) -> None:
        self._context = context
        self._hsr = context.hsr
        self._params = context.params
        self._period = context.params.period_s
        self._goal = goal
        self._feedback_log = feedback
        self._error = math.inf
        self._t0 = 0.0

    @property
    def goal(self) -> GoalT:
        """The goal being carried out."""
        return self._goal

    @property
    def error_m(self) -> float:
        """The goal's latest error [m, or rad for joint goals]; ``inf`` at first."""
        return self._error

    @abc.abstractmethod
    def start(self, time_s: float) -> Finish | None:
        """Begin the goal.

        Args:
            time_s: sim time the goal starts [s].

        Returns:
            A :class:`Finish` when the goal ends before moving, else ``None``.
        """

    @abc.abstractmethod
    def step(self, time_s: float) -> Finish | None:
        """One control period: sense, command, append feedback, judge.

        Args:
            time_s: sim time [s].

        Returns:
            A :class:`Finish` when the goal is over, else ``None``.
        """

    def _feedback(
        self,
        planned: FloatArray,
        executed: FloatArray,
        *,
        m_cap: float = 1.0,
        sigma_min: float = math.nan,
        phase: float = 0.0,
    ) -> None:
        """Append this period's feedback (positions (3,) [m], copied)."""
        self._feedback_log.append(
            self._hsr.time_s,
            planned,
            executed,
            m_cap,
            sigma_min,
            self._hsr.base_velocity_command(),
            phase,
        )
