"""Judging a trial with ground truth, as the paper did, after the robot is done.

The paper's success criterion: the object is grasped and stays in the gripper
until it is removed, and the robot did not collide strongly with the table. The
:class:`TrialJudge` watches the referee while the tree runs (was the object ever
held? how far did the base travel?) and, once the tree has finished, keeps the
robot still for a moment and checks again: an object that was held but is no
longer is a slip, one that never was is not grasped.

Referee reasons are physical outcomes, not the robot's opinion: ``collision``,
``slip``, ``not_grasped``, ``knocked_over``, ``not_placed``.
:func:`outcome_class` maps the robot's own failure reasons onto them so the two
can be compared (``executive/campaign/report.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import py_trees
from py_trees.common import Access

from executive.runner import RunResult, RunStart, TickRecord
from skills.failure import FailureReason
from skills.keys import TARGET_POSE
from skills.target import Target
from world import HSR, Sim
from world.referee import Referee

__all__ = (
    "JudgeParams",
    "RefereeReason",
    "TrialJudge",
    "Verdict",
    "outcome_class",
)

#: Fingers opening faster than this per tick are letting go [m].
_OPENING_M = 1e-3

RefereeReason = Literal[
    "collision", "slip", "not_grasped", "knocked_over", "not_placed"
]

_CLASSES: dict[FailureReason, RefereeReason] = {
    FailureReason.COLLISION: "collision",
    FailureReason.SLIP: "slip",
    FailureReason.KNOCKED_OVER: "knocked_over",
}


def outcome_class(reason: FailureReason | str | None, *, success: str = "held") -> str:
    """The referee reason a robot failure reason corresponds to.

    Args:
        reason: the robot's failure reason (``None``: it reported success).
        success: the task's success criterion (``held`` or ``placed``).

    Returns:
        ``success`` for no failure; otherwise ``collision``, ``slip``,
        ``knocked_over``, or, for every failure before the object was held
        (not detected, unreachable, missed grasp, ...), ``not_grasped``.
    """
    if reason is None:
        return "success"
    return _CLASSES.get(FailureReason(reason), "not_grasped")


@dataclass(frozen=True, slots=True, kw_only=True)
class JudgeParams:
    """How the referee judges.

    Attributes:
        strong_collision_N: a contact force between the robot and the table (or
            anything else fixed: floor, obstacles) above this is a strong collision
            [N]; the same 40 N at which the robot's own safety stop triggers, as
            the paper counted collisions that triggered a safety stop.
        hold_check_s: after the tree ends the robot keeps still this long before
            the final check ("stays in the gripper until removed") [s].
        placed_min_move_m: a placed object must have moved at least this far from
            where it was picked up [m].
        upright_cos: a placed object stands when its up axis is within
            ``acos(upright_cos)`` of vertical.
    """

    strong_collision_N: float = 40.0
    hold_check_s: float = 2.0
    placed_min_move_m: float = 0.05
    upright_cos: float = math.cos(math.radians(20.0))


@dataclass(frozen=True, slots=True, kw_only=True)
class Verdict:
    """The referee's judgement of one trial.

    Attributes:
        success: the trial succeeded by the task's criterion.
        reason: why not (a :data:`RefereeReason`), or ``None``.
        held_at_end: both fingers on the object and the table not, at the end.
        ever_held: the object was held at some tick.
        max_table_force_N: largest robot-environment (table, floor, obstacle)
            contact force [N].
        base_travel_m: distance the base travelled [m].
        object_moved_m: how far the object moved from its start [m].
        detections: each detection the robot acted on: its estimate and the
            horizontal error against the true object position at that moment.
    """

    success: bool
    reason: str | None
    held_at_end: bool
    ever_held: bool
    max_table_force_N: float
    base_travel_m: float
    object_moved_m: float
    detections: tuple[dict[str, Any], ...] = ()

    def as_json(self) -> dict[str, Any]:
        """The verdict as JSON-able values."""
        return {
            "success": self.success,
            "reason": self.reason,
            "held_at_end": self.held_at_end,
            "ever_held": self.ever_held,
            "max_table_force_N": round(self.max_table_force_N, 3),
            "base_travel_m": round(self.base_travel_m, 4),
            "object_moved_m": round(self.object_moved_m, 4),
        }


class TrialJudge:
    """A run observer that watches the referee, then judges the trial.

    Args:
        sim: the simulation (to keep still during the final check).
        hsr: the robot (held still during the final check).
        referee: ground truth.
        params: thresholds.
    """

    def __init__(
        self, sim: Sim, hsr: HSR, referee: Referee, params: JudgeParams | None = None
    ) -> None:
        self._sim = sim
        self._hsr = hsr
        self._referee = referee
        self.params = params or JudgeParams()
        self._ever_held = False
        self._in_fingers = False
        self._last_width = 0.0
        self._slipped = False
        self._travel = 0.0
        self._last_xy = np.zeros(2)
        self._start_object = np.zeros(3)
        self._detections: list[dict[str, Any]] = []
        self._target: object | None = None
        self._blackboard = py_trees.blackboard.Client(name="trial_judge")
        self._blackboard.register_key(
            key="target", access=Access.READ, remap_to="/" + TARGET_POSE
        )

    def on_start(self, start: RunStart) -> None:
        """Remember where the object and the base start."""
        del start
        self._ever_held = self._referee.object_held()
        self._in_fingers = self._between_fingers()
        self._last_width = self._hsr.gripper_width_m()
        self._slipped = False
        pose = self._hsr.base_pose()
        self._last_xy = np.array([pose.x_m, pose.y_m])
        self._travel = 0.0
        self._start_object = self._referee.object_position_m()
        self._detections = []
        self._target = None

    def on_tick(self, record: TickRecord) -> None:
        """Watch for the object being held and for detections; sum base travel."""
        self._ever_held = self._ever_held or self._referee.object_held()
        # The object leaving the fingers while they are not opening is a slip; while
        # they open, a release (the fingers' opening is the robot's, read as truth).
        in_fingers = self._between_fingers()
        width = self._hsr.gripper_width_m()
        if self._in_fingers and not in_fingers and self._ever_held:
            self._slipped = width <= self._last_width + _OPENING_M
        self._in_fingers = in_fingers
        self._last_width = width
        pose = self._hsr.base_pose()
        xy = np.array([pose.x_m, pose.y_m])
        self._travel += float(np.linalg.norm(xy - self._last_xy))
        self._last_xy = xy
        if self._blackboard.exists("target"):
            target = self._blackboard.get("target")
            if isinstance(target, Target) and target is not self._target:
                self._target = target
                truth = self._referee.object_position_m()
                # The referee's position is the object's base; the estimate is a
                # grasp point: compare horizontally, where both mean the centre.
                error = float(np.linalg.norm(target.position_world[:2] - truth[:2]))
                self._detections.append(
                    {
                        "sim_time_s": round(record.sim_time_s, 3),
                        "estimate_world": [
                            round(float(v), 4) for v in target.position_world
                        ],
                        "true_base_world": [round(float(v), 4) for v in truth],
                        "error_xy_m": round(error, 4),
                        "table_height_m": round(target.table_height_m, 4),
                    }
                )

    def on_finish(self, result: RunResult) -> None:
        """Nothing: :meth:`verdict` runs after the runner returns."""
        del result

    def _between_fingers(self) -> bool:
        contacts = self._referee.object_contacts()
        return contacts.left_finger and contacts.right_finger

    def verdict(self, success: str) -> Verdict:
        """Keep the robot still for the hold check, then judge.

        Args:
            success: the task's criterion, ``held`` or ``placed``.

        Returns:
            The verdict.
        """
        p = self.params
        self._hsr.hold()
        self._sim.advance(p.hold_check_s)
        referee = self._referee
        held = referee.object_held()
        self._ever_held = self._ever_held or held
        force = referee.max_robot_environment_force_N
        moved = float(np.linalg.norm(referee.object_position_m() - self._start_object))
        reason: str | None
        if force > p.strong_collision_N:
            reason = "collision"
        elif success == "placed":
            up = referee.object_pose()[:3, 2]
            contacts = referee.object_contacts()
            if held or contacts.left_finger or contacts.right_finger:
                reason = "not_placed"
            elif self._slipped:
                reason = "slip"  # lost from the closed gripper, not let go
            elif not self._ever_held or moved < p.placed_min_move_m:
                reason = "not_grasped" if not self._ever_held else "not_placed"
            elif not contacts.table or float(up[2]) < p.upright_cos:
                reason = "knocked_over"
            else:
                reason = None
        elif held:
            reason = None
        else:
            reason = "slip" if self._ever_held else "not_grasped"
        return Verdict(
            success=reason is None,
            reason=reason,
            held_at_end=held,
            ever_held=self._ever_held,
            max_table_force_N=force,
            base_travel_m=self._travel,
            object_moved_m=moved,
            detections=tuple(self._detections),
        )
