"""Judging a trial with ground truth, as the paper did, after the robot is done.

The :class:`TrialJudge` watches the referee while the tree runs (was the object
ever held? did it leave the fingers while they were not opening? how far did the
base travel? how good was each detection the robot acted on?). When the tree has
finished it holds the robot still; the runner runs the simulation on for the hold
check (:meth:`hold_s`); then :meth:`TrialJudge.verdict` gathers the
:class:`executive.trees.success.TrialFacts` and the tree's success criterion turns
them into the referee's reason.

Referee reasons are physical outcomes, not the robot's opinion: ``collision``,
``slip``, ``not_grasped``, ``knocked_over``, ``not_placed``.
:func:`outcome_class` maps the robot's own failure reasons onto them so the two
can be compared (``executive/campaign/report.py``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import py_trees
from py_trees.common import Access

from executive.runner import RunResult, RunStart, TickRecord
from executive.trees.success import (
    ObjectOutcome,
    SuccessCriterion,
    Thresholds,
    Tidied,
    TrialFacts,
)
from executive.trial.record import DetectionCheck, Verdict
from skills.failure import FailureReason
from skills.keys import GRASP_PLAN, TARGET_POSE
from skills.plan_grasp import GraspPlan
from skills.target import Target
from world import HSR
from world.referee import Referee
from world.robot import BaseTravel

__all__ = ("JudgeParams", "TrialJudge", "outcome_class")

#: Fingers opening faster than this per tick are letting go [m].
_OPENING_M = 1e-3

_CLASSES: dict[FailureReason, str] = {
    FailureReason.COLLISION: "collision",
    FailureReason.SLIP: "slip",
    FailureReason.KNOCKED_OVER: "knocked_over",
}


def outcome_class(reason: FailureReason | str | None) -> str:
    """The referee reason a robot failure reason corresponds to.

    Args:
        reason: the robot's failure reason (``None``: it reported success).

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
        hold_check_s: after the tree ends the robot keeps still this long before
            the final check ("stays in the gripper until removed") [s].
        thresholds: the criteria's thresholds (strong collision, placed).
    """

    hold_check_s: float = 2.0
    thresholds: Thresholds = field(default_factory=Thresholds)


class TrialJudge:
    """A run observer that watches the referee, then judges the trial.

    Args:
        hsr: the robot (held still for the final check; its gripper opening tells
            a release from a drop).
        referee: ground truth.
        params: thresholds and the hold check's length.
    """

    def __init__(
        self, hsr: HSR, referee: Referee, params: JudgeParams | None = None
    ) -> None:
        self._hsr = hsr
        self._referee = referee
        self.params = params or JudgeParams()
        self._ever_held = False
        self._in_fingers = False
        self._last_width = 0.0
        self._slipped = False
        self._travel = BaseTravel()
        self._start_object = np.zeros(3)
        self._detections: list[DetectionCheck] = []
        self._target: object | None = None
        self._blackboard = py_trees.blackboard.Client(name="trial_judge")
        self._blackboard.register_key(
            key="target", access=Access.READ, remap_to="/" + TARGET_POSE
        )
        self._blackboard.register_key(
            key="plan", access=Access.READ, remap_to="/" + GRASP_PLAN
        )
        self._plan: GraspPlan | None = None
        # A room's objects: where each started, and whether the robot ever had it.
        self._room = referee.has_room_objects
        self._start_surfaces: dict[str, str | None] = {}
        self._had: set[str] = set()

    @property
    def hold_s(self) -> float:
        """How long the runner keeps the sim going after the tree, for the check."""
        return self.params.hold_check_s

    @property
    def grasp_plan(self) -> dict[str, Any] | None:
        """The last grasp plan the robot acted on (``plan_grasp``), as plain data."""
        return None if self._plan is None else self._plan.summary()

    @property
    def detections(self) -> tuple[DetectionCheck, ...]:
        """Each detection the robot acted on, checked against the truth."""
        return tuple(self._detections)

    def on_start(self, start: RunStart) -> None:
        """Remember where the object and the base start."""
        del start
        self._ever_held = self._referee.object_held()
        self._in_fingers = self._between_fingers()
        self._last_width = self._hsr.gripper_width_m()
        self._slipped = False
        self._travel.reset(self._hsr.base_pose())
        self._start_object = self._referee.object_position_m()
        self._detections = []
        self._target = None
        self._plan = None
        self._had = set()
        if self._room:
            self._start_surfaces = {o.body: o.surface for o in self._referee.objects()}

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
        self._travel.update(self._hsr.base_pose())
        if self._room:
            for obj in self._referee.objects():
                if obj.touches_robot and obj.position_m[2] > self._lift_z(obj.body):
                    self._had.add(obj.body)
        if self._blackboard.exists("target"):
            target = self._blackboard.get("target")
            if isinstance(target, Target) and target is not self._target:
                self._target = target
                self._detections.append(self._check(target, record.sim_time_s))
        if self._blackboard.exists("plan"):
            plan = self._blackboard.get("plan")
            # Only a plan for this run's target: the blackboard keeps keys a tree
            # without planning does not clear.
            if isinstance(plan, GraspPlan) and plan.target is self._target:
                self._plan = plan

    def on_finish(self, result: RunResult) -> None:
        """Hold the robot still for the hold check the runner runs next."""
        del result
        self._hsr.hold()

    def _lift_z(self, body: str) -> float:
        """An object this high is off its start surface (2 cm above it) [m]."""
        return self._referee.start_height_m(body) + 0.02

    def _check(self, target: Target, sim_time_s: float) -> DetectionCheck:
        truth = self._referee.object_position_m()
        if self._room:
            # Among several objects the estimate is checked against the nearest.
            truth = min(
                (np.asarray(o.position_m) for o in self._referee.objects()),
                key=lambda p: float(np.linalg.norm(target.position_world[:2] - p[:2])),
            )
        # The referee's position is the object's base; the estimate is a grasp
        # point: compare horizontally, where both mean the centre.
        error = float(np.linalg.norm(target.position_world[:2] - truth[:2]))
        return DetectionCheck(
            sim_time_s=round(sim_time_s, 3),
            estimate_world=tuple(round(float(v), 4) for v in target.position_world),
            true_base_world=tuple(round(float(v), 4) for v in truth),
            error_xy_m=round(error, 4),
            table_height_m=round(target.table_height_m, 4),
        )

    def _between_fingers(self) -> bool:
        contacts = self._referee.object_contacts()
        return contacts.left_finger and contacts.right_finger

    def facts(self) -> TrialFacts:
        """What the referee sees now (call after the hold check)."""
        referee = self._referee
        held = referee.object_held()
        self._ever_held = self._ever_held or held
        contacts = referee.object_contacts()
        return TrialFacts(
            max_table_force_N=referee.max_robot_environment_force_N,
            held_at_end=held,
            ever_held=self._ever_held,
            slipped=self._slipped,
            finger_contact_at_end=contacts.left_finger or contacts.right_finger,
            on_table=contacts.table,
            up_z=float(referee.object_pose()[2, 2]),
            moved_m=float(
                np.linalg.norm(referee.object_position_m() - self._start_object)
            ),
            objects=self._objects(held),
            base_contacts=referee.base_contacts,
        )

    def _objects(self, held: bool) -> tuple[ObjectOutcome, ...]:
        if not self._room:
            return ()
        out = []
        for i, obj in enumerate(self._referee.objects()):
            had = obj.body in self._had or (i == 0 and (self._ever_held or held))
            out.append(
                ObjectOutcome(
                    body=obj.body,
                    start_surface=self._start_surfaces.get(obj.body),
                    end_surface=obj.surface,
                    up_z=obj.up_z,
                    ever_held=had,
                )
            )
        return tuple(out)

    def verdict(self, criterion: SuccessCriterion) -> Verdict:
        """Judge the trial by the tree's criterion (after the hold check).

        Args:
            criterion: the tree's success criterion.

        Returns:
            The verdict, its numbers rounded as the record keeps them.
        """
        facts = self.facts()
        reason = criterion.reason(facts, self.params.thresholds)
        room: dict[str, Any] = {}
        if facts.objects:
            moved = (
                criterion.moved(facts, self.params.thresholds)
                if isinstance(criterion, Tidied)
                else None
            )
            room = {
                "objects_moved": None if moved is None else moved[0],
                "objects_to_move": None if moved is None else moved[1],
                "navigation_collisions": facts.base_contacts,
                "max_base_contact_N": round(self._referee.max_base_contact_force_N, 3),
                "objects": tuple(
                    (o.body, o.start_surface, o.end_surface) for o in facts.objects
                ),
            }
        return Verdict(
            success=reason is None,
            reason=reason,
            held_at_end=facts.held_at_end,
            ever_held=facts.ever_held,
            max_table_force_N=round(facts.max_table_force_N, 3),
            base_travel_m=round(self._travel.distance_m, 4),
            object_moved_m=round(facts.moved_m, 4),
            **room,
        )
