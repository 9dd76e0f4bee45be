"""Success criteria: what a tree's ``success:`` key asks the referee to check.

A tree file names its criterion (``success: held`` or ``success: placed``); after
the run the trial's judge (:class:`executive.trial.judge.TrialJudge`) gathers the
ground-truth :class:`TrialFacts` and the criterion turns them into a referee
reason, or ``None`` for success. The criteria are pure: no simulation, no referee,
only the facts, so they can be tested and listed without a world.

The paper's criterion (:class:`Held`): the object is grasped and stays in the
gripper until it is removed, and the robot did not collide strongly with the
table. Every criterion checks the strong collision first (the template method
:meth:`SuccessCriterion.reason`).
"""

from __future__ import annotations

import abc
import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import ClassVar, Literal

__all__ = (
    "SUCCESS_CRITERIA",
    "Held",
    "Placed",
    "RefereeReason",
    "SuccessCriterion",
    "Thresholds",
    "TrialFacts",
)

#: The referee's reasons: physical outcomes, not the robot's opinion.
RefereeReason = Literal[
    "collision", "slip", "not_grasped", "knocked_over", "not_placed"
]


@dataclass(frozen=True, slots=True, kw_only=True)
class TrialFacts:
    """What the referee saw, from ground truth, once the hold check is over.

    Attributes:
        max_table_force_N: the largest robot-environment (table, floor,
            obstacles) contact force of the trial [N].
        held_at_end: both fingers on the object and the table not, now.
        ever_held: the object was held at some tick.
        slipped: the object left fingers that were not opening (a drop, not a
            release).
        finger_contact_at_end: either finger touches the object now.
        on_table: the object touches the table now.
        up_z: the z component of the object's up axis (1: upright).
        moved_m: how far the object moved from where it started [m].
    """

    max_table_force_N: float
    held_at_end: bool
    ever_held: bool
    slipped: bool
    finger_contact_at_end: bool
    on_table: bool
    up_z: float
    moved_m: float


@dataclass(frozen=True, slots=True, kw_only=True)
class Thresholds:
    """The referee's thresholds.

    Attributes:
        strong_collision_N: a contact force between the robot and the table (or
            anything else fixed) above this is a strong collision [N], judged
            from MuJoCo's contact forces, independently of the robot's own safety
            stop (which reads only the wrist sensor, the joint efforts and the
            bumper; ``wholebody.safety`` in the robot file).
        placed_min_move_m: a placed object must have moved at least this far from
            where it was picked up [m].
        upright_cos: a placed object stands when its up axis is within
            ``acos(upright_cos)`` of vertical.
    """

    strong_collision_N: float = 40.0
    placed_min_move_m: float = 0.05
    upright_cos: float = math.cos(math.radians(20.0))


class SuccessCriterion(abc.ABC):
    """A way to judge a trial from the referee's facts.

    Contract: :meth:`_judge` returns a :data:`RefereeReason` or ``None`` (success)
    from the facts alone; it is called only when there was no strong collision
    (:meth:`reason` checks that first, for every criterion).
    """

    #: The name a tree file's ``success:`` key uses.
    name: ClassVar[str]
    #: One line for docs and ``lucy tree``.
    summary: ClassVar[str]

    def reason(self, facts: TrialFacts, thresholds: Thresholds) -> RefereeReason | None:
        """Judge a trial.

        Args:
            facts: what the referee saw.
            thresholds: the referee's thresholds.

        Returns:
            ``None`` for success, else why the trial failed.
        """
        if facts.max_table_force_N > thresholds.strong_collision_N:
            return "collision"
        return self._judge(facts, thresholds)

    @abc.abstractmethod
    def _judge(self, facts: TrialFacts, thresholds: Thresholds) -> RefereeReason | None:
        """Judge a trial without a strong collision."""

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"


class Held(SuccessCriterion):
    """The paper's criterion: the object is still held after the hold check."""

    name = "held"
    summary = "the object is in the gripper at the end (the paper's Table 1)"

    def _judge(self, facts: TrialFacts, thresholds: Thresholds) -> RefereeReason | None:
        del thresholds
        if facts.held_at_end:
            return None
        return "slip" if facts.ever_held else "not_grasped"


class Placed(SuccessCriterion):
    """Pick and place: the object was moved, let go, and stands on the table."""

    name = "placed"
    summary = "the object was moved, released, and stands upright on the table"

    def _judge(self, facts: TrialFacts, thresholds: Thresholds) -> RefereeReason | None:
        if facts.held_at_end or facts.finger_contact_at_end:
            return "not_placed"
        if facts.slipped:
            return "slip"  # lost from the closed gripper, not let go
        if not facts.ever_held:
            return "not_grasped"
        if facts.moved_m < thresholds.placed_min_move_m:
            return "not_placed"
        if not facts.on_table or facts.up_z < thresholds.upright_cos:
            return "knocked_over"
        return None


#: Every criterion by name (the valid values of a tree file's ``success:``).
SUCCESS_CRITERIA: Mapping[str, SuccessCriterion] = MappingProxyType(
    {criterion.name: criterion for criterion in (Held(), Placed())}
)
