"""Conditions: leaves that answer a question in one tick, never RUNNING.

:class:`Condition` is the base of every condition (``object_held`` and the like);
a subclass implements :meth:`Condition.holds` and names the reason its failure
carries. Concrete robot conditions are added here with the skills that need them.
"""

from __future__ import annotations

import abc
from typing import Any, ClassVar, TypeVar, final

from py_trees.common import Status

from skills.failure import FailureReason
from skills.skill import Skill

__all__ = ("Condition",)

P = TypeVar("P")


class Condition(Skill[P], abc.ABC):
    """A check: SUCCESS when :meth:`holds`, else FAILURE with :attr:`REASON`.

    Contract for a subclass (template method: the base owns ``update``):

    - implement :meth:`holds`: read sensors or the blackboard, decide, no
      commands and no state kept between ticks;
    - set :attr:`REASON` to the failure reason a false condition means
      (``object_held`` false after a grasp is a ``slip``);
    - optionally override :meth:`explain` with the measured facts.

    ``update`` is sealed, so a condition can never return RUNNING.
    """

    #: The reason carried by the failure when the condition is false.
    REASON: ClassVar[FailureReason] = FailureReason.CONDITION_FAILED

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "update" in cls.__dict__:
            raise TypeError(
                f"{cls.__name__} overrides update: a condition implements holds()"
            )

    @abc.abstractmethod
    def holds(self) -> bool:
        """Return whether the condition is true now."""

    def explain(self) -> str:
        """Return why the condition is false, one sentence with the facts."""
        return f"condition {self.name!r} does not hold"

    @final
    def update(self) -> Status:
        """Return SUCCESS when the condition holds, else a typed FAILURE."""
        if self.holds():
            self.feedback_message = "holds"
            return Status.SUCCESS
        return self.fail(self.REASON, self.explain())
