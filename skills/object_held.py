"""``object_held``: a condition, true while the object is between the fingers.

Judged from what the gripper senses: its opening (a closed gripper holds
nothing) and the contact force on each finger. When ``grasp`` recorded the opening
at which its grip settled, an opening that has since shrunk by more than
``max_closing_m`` also means the object slipped out from between the pads. A false
condition is a ``slip``: the object was held once, and now it is not.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Annotated

from py_trees.common import Status
from pydantic import Field

from common import SPEC_CONFIG
from skills.conditions import Condition
from skills.context import RobotHandles, SkillContext
from skills.failure import FailureReason
from skills.grip import grip_problem
from skills.keys import GRASP_WIDTH
from skills.skill import Skill

__all__ = ("HoldSteady", "HoldSteadyParams", "ObjectHeld", "ObjectHeldParams")


@dataclass(frozen=True, slots=True, kw_only=True)
class ObjectHeldParams:
    """Parameters of ``object_held``.

    Attributes:
        min_width_m: an opening below this holds nothing [m].
        min_contact_N: each finger must press with at least this force [N].
        max_closing_m: the opening may shrink this much since the grip settled [m].
    """

    __pydantic_config__ = SPEC_CONFIG
    min_width_m: float = 0.008
    min_contact_N: float = 0.3
    max_closing_m: float = 0.015


class ObjectHeld(Condition[ObjectHeldParams]):
    """SUCCESS while the gripper holds something, else a ``slip`` failure."""

    Params = ObjectHeldParams
    INPUTS = MappingProxyType({"width": GRASP_WIDTH})
    REASON = FailureReason.SLIP

    def on_setup(self, context: SkillContext) -> None:
        """Take the robot."""
        self._robot: RobotHandles = context.require_robot(self.name)

    def _problem(self) -> str | None:
        settled = self.read("width", float) if self.has("width") else None
        return held_problem(self._robot, self.params, settled)

    def holds(self) -> bool:
        """Whether the gripper holds something now."""
        return self._problem() is None

    def explain(self) -> str:
        """The sensed facts behind a false condition."""
        return self._problem() or "holds"


def held_problem(
    robot: RobotHandles, params: ObjectHeldParams, settled_m: float | None
) -> str | None:
    """Why the gripper does not hold the object now, or ``None`` when it does.

    Args:
        robot: the robot handles.
        params: the thresholds.
        settled_m: the opening at which the grip settled (``grasp``), if known [m].
    """
    hsr = robot.hsr
    problem = grip_problem(
        hsr, min_width_m=params.min_width_m, min_contact_N=params.min_contact_N
    )
    if problem is not None:
        return problem
    width = hsr.gripper_width_m()
    if settled_m is not None and settled_m - width > params.max_closing_m:
        return (
            f"opening {width * 1000:.1f} mm, {1000 * (settled_m - width):.1f} mm "
            "narrower than when the grip settled"
        )
    return None


@dataclass(frozen=True, slots=True, kw_only=True)
class HoldSteadyParams(ObjectHeldParams):
    """Parameters of ``hold_steady``: those of ``object_held``, and how long.

    Attributes:
        duration_s: keep still and watch the grip this long [s].
        max_narrowing_m: the opening may narrow this much while the robot keeps
            still [m]: a grip that holds does not close further; one that keeps
            closing has the object sliding out from between the pads.
    """

    __pydantic_config__ = SPEC_CONFIG
    duration_s: Annotated[float, Field(ge=0.0, le=60.0)] = 2.0
    max_narrowing_m: Annotated[float, Field(gt=0.0)] = 0.003


class HoldSteady(Skill[HoldSteadyParams]):
    """Keep still for ``duration_s`` and watch the grip: a slip fails at once.

    ``object_held`` answers in one tick; an object held by its rim or a ball held
    off-centre can leave the fingers a second later. Before a task reports
    success, this waits (commanding nothing) and checks the grip every tick, so
    a grip that will not last is a ``slip`` the tree can recover from, not a
    success the referee's hold check then refutes.
    """

    Params = HoldSteadyParams
    INPUTS = MappingProxyType({"width": GRASP_WIDTH})
    OPTIONAL_INPUTS = frozenset({"width"})
    REPR_PARAMS = ("duration_s",)

    def on_setup(self, context: SkillContext) -> None:
        """Take the robot."""
        self._robot: RobotHandles = context.require_robot(self.name)
        self._start_s = 0.0
        self._start_width_m = 0.0

    def initialise(self) -> None:
        """Start watching; nothing is commanded (the robot keeps its last goal)."""
        self._start_s = self.context.clock.now()
        self._start_width_m = self._robot.hsr.gripper_width_m()

    def update(self) -> Status:
        """Fail with ``slip`` as soon as the grip is lost; succeed after the wait."""
        settled = self.read("width", float) if self.has("width") else None
        problem = held_problem(self._robot, self.params, settled)
        narrowed = self._start_width_m - self._robot.hsr.gripper_width_m()
        if problem is None and narrowed > self.params.max_narrowing_m:
            problem = (
                f"the opening narrowed by {narrowed * 1000:.1f} mm while holding "
                "still (the object is sliding out)"
            )
        if problem is not None:
            watched = self.context.clock.now() - self._start_s
            return self.fail(
                FailureReason.SLIP,
                f"{problem} after {watched:.1f} s of holding still",
                {"watched_s": round(watched, 3)},
            )
        if self.context.clock.now() - self._start_s >= self.params.duration_s - 1e-9:
            self.feedback_message = "held steady"
            return Status.SUCCESS
        self.feedback_message = "holding still"
        return Status.RUNNING
