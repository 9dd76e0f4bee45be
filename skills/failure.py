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
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import py_trees

__all__ = (
    "NODE_PATH_SEPARATOR",
    "Failure",
    "FailureReason",
    "FailureSource",
    "node_path",
)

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
    #: A node returned FAILURE without a typed reason (e.g. an inverter).
    UNSPECIFIED = "unspecified"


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
    """

    reason: FailureReason
    node: str
    sim_time_s: float
    message: str

    def as_json(self) -> dict[str, Any]:
        """Return the JSON form used in run results.

        Returns:
            ``{"reason", "node", "sim_time", "message"}`` with plain types.
        """
        return {
            "reason": self.reason.value,
            "node": self.node,
            "sim_time": self.sim_time_s,
            "message": self.message,
        }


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
