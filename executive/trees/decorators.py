"""Decorators the stock py_trees set lacks: a timeout in simulation time.

py_trees' own ``Timeout`` reads ``time.monotonic()``; a simulated robot runs faster
or slower than the wall clock, so task trees use :class:`SimTimeout`, which reads
the run's :class:`skills.context.Clock` (STYLE principle 9).
"""

from __future__ import annotations

from typing import Any

import py_trees
from py_trees.common import Access, Status

from executive.errors import RunnerError
from skills.context import Clock, SkillContext
from skills.failure import Failure, FailureReason, node_path
from skills.keys import FAILURE

__all__ = ("SimTimeout",)

#: Slack when comparing sim times [s]: sim time is a sum of float steps, so the
#: deadline tick may read a hair below it; far below any physics step (~1e-3 s).
_TIME_EPS_S = 1e-9


class SimTimeout(py_trees.decorators.Decorator):
    """Fail the child when it is still RUNNING ``duration_s`` of sim time after entry.

    Tick table (duration 1.0 s, ticks every 0.5 s, child always RUNNING)::

        t = 0.0  child R  timeout R   (deadline 1.0 s)
        t = 0.5  child R  timeout R
        t = 1.0  child I  timeout F   (child stopped to INVALID, reason timeout)

    The child is ticked on the deadline tick first; if it finishes then, its
    result stands. Otherwise the child is stopped (``terminate(INVALID)``, which
    leaves the robot safe) and the decorator fails with a
    :class:`skills.failure.Failure` of reason ``timeout``.

    Args:
        name: the node name.
        child: the decorated node.
        duration_s: sim time the child may stay RUNNING [s] (> 0).

    Raises:
        ValueError: ``duration_s`` is not positive.
    """

    def __init__(
        self, name: str, child: py_trees.behaviour.Behaviour, duration_s: float
    ):
        if not duration_s > 0.0:
            raise ValueError(f"SimTimeout duration_s must be > 0, got {duration_s}")
        super().__init__(name=name, child=child)
        self.duration_s = float(duration_s)
        self._clock: Clock | None = None
        self._deadline_s = 0.0
        self._failure: Failure | None = None
        self._blackboard = self.attach_blackboard_client(name=name)
        self._blackboard.register_key(
            key="failure", access=Access.WRITE, remap_to="/" + FAILURE
        )

    def setup(self, **kwargs: Any) -> None:
        """Take the clock from the run's context.

        Args:
            **kwargs: ``context=SkillContext(...)``.

        Raises:
            RunnerError: no context was given.
        """
        context = kwargs.get("context")
        if not isinstance(context, SkillContext):
            raise RunnerError(
                f"SimTimeout {self.name!r} needs setup(context=SkillContext(...))"
            )
        self._clock = context.clock

    def initialise(self) -> None:
        """Start the deadline at entry."""
        self._deadline_s = self._now() + self.duration_s
        self.feedback_message = ""

    def update(self) -> Status:
        """Fail on the deadline if the child still runs, else reflect the child.

        Returns:
            The child's status, or FAILURE at the deadline.
        """
        now = self._now()
        child = self.decorated
        if child.status == Status.RUNNING and now >= self._deadline_s - _TIME_EPS_S:
            tip = child.tip()
            running = node_path(tip) if tip is not None else child.name
            child.stop(Status.INVALID)
            self._failure = Failure(
                reason=FailureReason.TIMEOUT,
                node=node_path(self),
                sim_time_s=now,
                message=(
                    f"{child.name!r} still running {self.duration_s:g} s of sim "
                    f"time after entry (was running {running!r})"
                ),
                facts={"duration_s": self.duration_s, "running": running},
            )
            self._blackboard.set("failure", self._failure, overwrite=True)
            self.feedback_message = f"timeout: {self._failure.message}"
            return Status.FAILURE
        if child.status == Status.RUNNING:
            self.feedback_message = f"{self._deadline_s - now:.3f} s left"
        return child.status

    @property
    def failure(self) -> Failure | None:
        """The timeout recorded most recently, or ``None``."""
        return self._failure

    def _now(self) -> float:
        if self._clock is None:
            raise RunnerError(f"SimTimeout {self.name!r} ticked before setup")
        return self._clock.now()
