"""Typed failure reasons and the failure value a skill reports with FAILURE.

A skill that cannot do its job returns ``FAILURE`` and records a :class:`Failure`
(reason, node path, sim time, message). The executive walks the tree after each tick
and surfaces the failure that caused the run to fail (``executive/trees/failures.py``).
The reasons are the taxonomy of ``docs/failures.md``: each is detected from what the
robot senses (gripper opening, finger contacts, wrist force, the planned-versus-
executed deviation), never from ground truth.

This module lives in ``skills`` because skills produce failures; ``executive`` reads
them and ``skills`` may not import ``executive``.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import py_trees

__all__ = (
    "NODE_PATH_SEPARATOR",
    "Fact",
    "Failure",
    "FailureReason",
    "FailureSource",
    "RecoveryAttempt",
    "node_path",
)

#: A measured fact a failure carries (a number with its unit in the name, a name,
#: a flag): ``{"opening_m": 0.002}``.
Fact = float | int | str | bool

#: Joins node names into a node path ("grasp_object/retry/detect").
NODE_PATH_SEPARATOR = "/"


class FailureReason(enum.StrEnum):
    """Why a node failed; the values are the names used in YAML, JSON and docs.

    See ``docs/failures.md`` for how each is detected and what recovers from it.
    Preemption is deliberately not a reason: a preempted node goes to ``INVALID``,
    not ``FAILURE``, and its ``terminate(INVALID)`` leaves the robot safe.
    """

    #: Perception found no object matching the request on the surface in view.
    NOT_DETECTED = "not_detected"
    #: No base pose / arm configuration reaches the target (IK or workspace check).
    UNREACHABLE = "unreachable"
    #: A commanded or planned configuration leaves the joint limits.
    JOINT_LIMIT = "joint_limit"
    #: A safety stop: contact or wrist force above the safety threshold.
    COLLISION = "collision"
    #: Planning found the motion would bring a robot link into the perceived table
    #: or object: predicted before anything moved (``plan_grasp``).
    PREDICTED_COLLISION = "predicted_collision"
    #: The executed hand path deviated from the planned one beyond tolerance.
    TRACKING_ERROR = "tracking_error"
    #: The gripper closed on nothing (opening below the empty-hand threshold).
    MISSED_GRASP = "missed_grasp"
    #: The object was held after closing, then lost (opening or contacts dropped).
    SLIP = "slip"
    #: After release the placed object does not stand upright.
    KNOCKED_OVER = "knocked_over"
    #: The primitive library has no primitive for this skill in this context.
    NO_PRIMITIVE = "no_primitive"
    #: The whole-body server rejected or aborted a goal for another reason.
    CONTROLLER_ERROR = "controller_error"
    #: A sim-time limit expired: a ``timeout`` decorator or the run's budget.
    TIMEOUT = "timeout"
    #: A generic condition node found its condition false.
    CONDITION_FAILED = "condition_failed"
    #: ``move_to`` found no path for the base on the room map (with the laser's
    #: returns added), or the path stayed blocked after replanning.
    PATH_BLOCKED = "path_blocked"
    #: A node returned FAILURE without a typed reason (e.g. an inverter).
    UNSPECIFIED = "unspecified"


@dataclass(frozen=True, slots=True, kw_only=True)
class RecoveryAttempt:
    """One recovery a ``recover`` node ran: what failed, what it tried, how it went.

    Attributes:
        recover: the path of the ``recover`` node.
        attempt: 1 for the first recovery that node ran in this entry, 2, ...
        reason: the reason of the failure it answered.
        failed_node: the path of the node that failed.
        message: that failure's message.
        branch: the path of the recovery branch that ran.
        started_s: sim time the branch was entered [s].
        ended_s: sim time it finished, or ``None`` while it runs (or when the run
            ended first).
        outcome: ``"helped"`` (the branch succeeded), ``"failed"`` (it failed:
            the next failure is answered by the next attempt, if any),
            ``"running"`` (the run ended while it ran) or ``"stopped"``
            (preempted from above).
        branch_failure: the reason the branch failed with (outcome ``failed``).
    """

    recover: str
    attempt: int
    reason: FailureReason
    failed_node: str
    message: str
    branch: str
    started_s: float
    ended_s: float | None = None
    outcome: str = "running"
    branch_failure: FailureReason | None = None

    @property
    def duration_s(self) -> float:
        """Sim time the branch ran [s] (0 until it ended)."""
        return 0.0 if self.ended_s is None else self.ended_s - self.started_s

    def as_json(self) -> dict[str, Any]:
        """The JSON form used in run results and trial records."""
        return {
            "recover": self.recover,
            "attempt": self.attempt,
            "reason": self.reason.value,
            "failed_node": self.failed_node,
            "message": self.message,
            "branch": self.branch,
            "started_s": self.started_s,
            "ended_s": self.ended_s,
            "outcome": self.outcome,
            "branch_failure": None
            if self.branch_failure is None
            else self.branch_failure.value,
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> RecoveryAttempt:
        """Read what :meth:`as_json` wrote."""
        ended = data.get("ended_s")
        after = data.get("branch_failure")
        return cls(
            recover=str(data["recover"]),
            attempt=int(data["attempt"]),
            reason=FailureReason(data["reason"]),
            failed_node=str(data["failed_node"]),
            message=str(data["message"]),
            branch=str(data["branch"]),
            started_s=float(data["started_s"]),
            ended_s=None if ended is None else float(ended),
            outcome=str(data["outcome"]),
            branch_failure=None if after is None else FailureReason(after),
        )


@dataclass(frozen=True, slots=True, kw_only=True)
class Failure:
    """One typed failure of one node.

    Attributes:
        reason: why it failed.
        node: the node path, names from the root joined by ``/``
            (see :func:`node_path`).
        sim_time_s: sim time at which the node failed [s].
        message: one human-readable sentence with the measured facts
            ("gripper opening 0.002 m < 0.005 m after closing").
        facts: the measured facts as values, units in the names
            (``{"opening_m": 0.002, "phase": "close"}``); a plain dict, so
            failures pickle to campaign workers and back: do not mutate it.
        attempt: how many times the failing node had been entered in this run
            when it failed (1: its first run).
        history: for a ``recover`` node that gave up, the recoveries it tried
            (the failure is then the original one, restated); empty otherwise.
    """

    reason: FailureReason
    node: str
    sim_time_s: float
    message: str
    facts: Mapping[str, Fact] = field(default_factory=dict)
    attempt: int = 1
    history: tuple[RecoveryAttempt, ...] = ()

    def as_json(self) -> dict[str, Any]:
        """Return the JSON form used in run results.

        Returns:
            ``{"reason", "node", "sim_time", "message"}`` with plain types, plus
            ``"facts"`` when there are any, ``"attempt"`` after the first and
            ``"history"`` when there is one (so records written before these
            were kept read and compare as before).
        """
        data: dict[str, Any] = {
            "reason": self.reason.value,
            "node": self.node,
            "sim_time": self.sim_time_s,
            "message": self.message,
        }
        if self.facts:
            data["facts"] = dict(self.facts)
        if self.attempt != 1:
            data["attempt"] = self.attempt
        if self.history:
            data["history"] = [h.as_json() for h in self.history]
        return data

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Failure:
        """Read what :meth:`as_json` wrote.

        Records from before facts and attempts were kept read with none and 1.
        """
        return cls(
            reason=FailureReason(data["reason"]),
            node=str(data["node"]),
            sim_time_s=float(data["sim_time"]),
            message=str(data["message"]),
            facts=dict(data.get("facts", {})),
            attempt=int(data.get("attempt", 1)),
            history=tuple(
                RecoveryAttempt.from_json(h) for h in data.get("history", ())
            ),
        )


@runtime_checkable
class FailureSource(Protocol):
    """A node that records a typed :class:`Failure` when it returns FAILURE.

    :class:`skills.skill.Skill` and ``executive.trees.decorators.SimTimeout`` are
    failure sources; the executive reads :attr:`failure` after each tick.
    """

    @property
    def failure(self) -> Failure | None:
        """The failure recorded most recently, or ``None``."""
        ...


def node_path(behaviour: py_trees.behaviour.Behaviour) -> str:
    """Return the path of a node: the names from the tree's root to it.

    Args:
        behaviour: any node of a built tree.

    Returns:
        Names joined by :data:`NODE_PATH_SEPARATOR`, root first
        (``"grasp_object/retry/detect"``); a lone node's path is its name.
    """
    names: list[str] = []
    node: py_trees.behaviour.Behaviour | None = behaviour
    while node is not None:
        names.append(node.name)
        node = node.parent
    return NODE_PATH_SEPARATOR.join(reversed(names))
