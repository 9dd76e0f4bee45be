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

The room tasks' criteria take settings (``success: {fetched: {to: counter}}``,
:data:`ROOM_CRITERIA`): :class:`Fetched` (the trial's object stands on the named
surface) and :class:`Tidied` (every object that stood on one surface stands on
the other). Both also fail a trial in which the base touched anything
(``navigation_collision``): in a room the base is what drives between the
furniture, and the HSR's base touches nothing in normal use.
"""

from __future__ import annotations

import abc
import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import ClassVar, Literal

__all__ = (
    "ROOM_CRITERIA",
    "SUCCESS_CRITERIA",
    "Fetched",
    "Held",
    "ObjectOutcome",
    "Placed",
    "RefereeReason",
    "SuccessCriterion",
    "Thresholds",
    "Tidied",
    "TrialFacts",
)

#: The referee's reasons: physical outcomes, not the robot's opinion.
RefereeReason = Literal[
    "collision",
    "slip",
    "not_grasped",
    "knocked_over",
    "not_placed",
    "navigation_collision",
]


@dataclass(frozen=True, slots=True, kw_only=True)
class ObjectOutcome:
    """Where one object of a room started and ended (ground truth).

    Attributes:
        body: the object's body.
        start_surface: the surface it stood on at the start.
        end_surface: the surface it rests on at the end (``floor``; ``None``:
            held, or on another object).
        up_z: the z component of its up axis at the end (1: upright).
        ever_held: it was between both fingers at some tick.
    """

    body: str
    start_surface: str | None
    end_surface: str | None
    up_z: float
    ever_held: bool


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
        objects: every object of the scene, the trial's first (a room's).
        base_contacts: times the base's own geoms touched anything.
    """

    max_table_force_N: float
    held_at_end: bool
    ever_held: bool
    slipped: bool
    finger_contact_at_end: bool
    on_table: bool
    up_z: float
    moved_m: float
    objects: tuple[ObjectOutcome, ...] = ()
    base_contacts: int = 0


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


class _RoomCriterion(SuccessCriterion):
    """A room task's criterion: no base contact, then :meth:`_objects`."""

    def _judge(self, facts: TrialFacts, thresholds: Thresholds) -> RefereeReason | None:
        if facts.base_contacts > 0:
            return "navigation_collision"
        return self._objects(facts, thresholds)

    @abc.abstractmethod
    def _objects(
        self, facts: TrialFacts, thresholds: Thresholds
    ) -> RefereeReason | None:
        """Judge the objects."""

    @staticmethod
    def _outcome(
        obj: ObjectOutcome, to: str, thresholds: Thresholds
    ) -> RefereeReason | None:
        """Whether one object stands upright on ``to``, else why not."""
        if obj.end_surface == to:
            if obj.up_z < thresholds.upright_cos:
                return "knocked_over"
            return None
        if not obj.ever_held:
            return "not_grasped"
        if obj.end_surface is None:
            return "not_placed"  # still held, or left on something else
        return "slip" if obj.end_surface == "floor" else "not_placed"


class Fetched(_RoomCriterion):
    """Fetch: the trial's object stands upright on the surface ``to``.

    Args:
        to: the surface's name in the room.
    """

    name = "fetched"
    summary = (
        "the object stands upright on the surface `to`, and the base touched "
        "nothing (fetch.yaml)"
    )

    def __init__(self, *, to: str) -> None:
        self.to = to

    def _objects(
        self, facts: TrialFacts, thresholds: Thresholds
    ) -> RefereeReason | None:
        if not facts.objects:
            return "not_placed"
        return self._outcome(facts.objects[0], self.to, thresholds)

    def __repr__(self) -> str:
        return f"Fetched(to={self.to!r})"


class Tidied(_RoomCriterion):
    """Tidy-up: every object that stood on ``source`` stands upright on ``to``.

    Args:
        source: the surface to clear (the file's ``from``).
        to: the surface to put them on.
    """

    name = "tidied"
    summary = (
        "every object that stood on the surface `from` stands upright on `to`, "
        "and the base touched nothing (tidy_table.yaml)"
    )

    def __init__(self, *, source: str, to: str) -> None:
        self.source = source
        self.to = to

    def moved(self, facts: TrialFacts, thresholds: Thresholds) -> tuple[int, int]:
        """Objects moved and objects to move."""
        todo = [o for o in facts.objects if o.start_surface == self.source]
        done = sum(self._outcome(o, self.to, thresholds) is None for o in todo)
        return done, len(todo)

    def _objects(
        self, facts: TrialFacts, thresholds: Thresholds
    ) -> RefereeReason | None:
        todo = [o for o in facts.objects if o.start_surface == self.source]
        if not todo:
            return "not_placed"
        for obj in todo:
            reason = self._outcome(obj, self.to, thresholds)
            if reason is not None:
                return reason
        return None

    def __repr__(self) -> str:
        return f"Tidied(source={self.source!r}, to={self.to!r})"


#: Every criterion by name (the valid values of a tree file's ``success:``).
SUCCESS_CRITERIA: Mapping[str, SuccessCriterion] = MappingProxyType(
    {criterion.name: criterion for criterion in (Held(), Placed())}
)

#: The criteria that take settings (``success: {<name>: {<key>: <value>}}``):
#: name -> (the settings' keys as the file writes them, the factory).
ROOM_CRITERIA: Mapping[str, tuple[tuple[str, ...], type[_RoomCriterion]]] = (
    MappingProxyType(
        {"fetched": (("to",), Fetched), "tidied": (("from", "to"), Tidied)}
    )
)
