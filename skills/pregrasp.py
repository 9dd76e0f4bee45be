"""``pregrasp``: the arm to the pregrasp of the planned approach, or of the surface.

With a grasp plan on the blackboard (``plan_grasp``), the arm goes to the pregrasp
computed for the chosen approach and this target, through the configurations the
plan's swing check chose (the planner's own ``high_via`` / ``low_via``, and those it
added; this skill's vias are then not used). Without one, as in the paper: one
pregrasp configuration per surface (a lower one for low surfaces), chosen here from
the detected table height rather than from a scene name the robot could not know.
The joints move together (one minimum-jerk profile) so the hand does not sweep
through the table.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from types import MappingProxyType

from common import SPEC_CONFIG
from skills.context import RobotHandles
from skills.keys import GRASP_PLAN, TARGET_POSE
from skills.plan_grasp import current_plan
from skills.sequenced import SequencedSkill
from skills.steps import GoalStep, Step
from skills.surface import SurfaceChoice, target_surface
from skills.target import Target
from world.wholebody.goals import ArmConfigurationGoal, BasePoseGoal

__all__ = ("Pregrasp", "PregraspParams")


@dataclass(frozen=True, slots=True, kw_only=True)
class PregraspParams:
    """Parameters of ``pregrasp``.

    Attributes:
        surface: ``auto`` (from the detected table height), ``high`` or ``low``.
        high: configuration for high surfaces (``configs/robots/hsrb.yaml``).
        low: configuration for low surfaces.
        high_via: a configuration passed through on the way to ``high``, or
            ``None``.
        low_via: the same for ``low``; the default raises the lift first so the
            arm's swing down to the low pregrasp passes above the objects.
        tolerance_rad: joint tolerance [rad or m].
        timeout_s: sim-time budget [s].
    """

    __pydantic_config__ = SPEC_CONFIG
    surface: SurfaceChoice = "auto"
    high: str = "pregrasp_high"
    low: str = "pregrasp_low"
    high_via: str | None = None
    low_via: str | None = "pregrasp_low_via"
    tolerance_rad: float = 0.01
    timeout_s: float = 20.0


class Pregrasp(SequencedSkill[PregraspParams]):
    """Move the arm to the pregrasp configuration for the target's surface."""

    Params = PregraspParams
    INPUTS = MappingProxyType({"target": TARGET_POSE, "plan": GRASP_PLAN})
    OPTIONAL_INPUTS = frozenset({"plan"})
    REPR_PARAMS = ("surface", "high", "low")

    def on_robot_setup(self, robot: RobotHandles) -> None:
        """Check the configurations exist in the robot file."""
        p = self.params
        robot.check_configurations(self.name, (p.high, p.low, p.high_via, p.low_via))

    def plan(self) -> Sequence[Step]:
        """The planned approach's pregrasp, else the target's surface class's."""
        target = self.read("target", Target)
        p = self.params
        cls = target_surface(p.surface, target, self.robot.hsr.spec)
        name, via = (p.low, p.low_via) if cls == "low" else (p.high, p.high_via)
        plan = current_plan(self, target)
        if plan is not None:
            steps: list[Step] = []
            if plan.base_world is not None:
                x, y, yaw = plan.base_world
                base = BasePoseGoal(x_m=x, y_m=y, yaw_rad=yaw)
                steps.append(GoalStep("base for the approach", lambda: base))
            for label, positions in plan.pregrasp_via:
                goal = self._goal_for(label, dict(positions))
                steps.append(GoalStep(f"to {label}", goal))
            if plan.pregrasp is not None:
                label = f"pregrasp_{plan.approach.name}"
                goal = self._goal_for(label, dict(plan.pregrasp))
                steps.append(GoalStep(f"to {label}", goal))
            else:
                assert plan.pregrasp_name is not None
                name = plan.pregrasp_name
                steps.append(GoalStep(f"to {name}", self._goal_for(name)))
            return tuple(steps)
        names = (name,) if via is None else (via, name)
        return tuple(GoalStep(f"to {n}", self._goal_for(n)) for n in names)

    def _goal_for(
        self, name: str, positions: dict[str, float] | None = None
    ) -> Callable[[], ArmConfigurationGoal]:
        """The goal to the robot file's configuration ``name``, or to ``positions``."""
        hsr = self.robot.hsr
        if positions is None:
            positions = {
                j: v
                for j, v in hsr.configuration(name).items()
                if j in hsr.commandable_joints
            }
        goal = ArmConfigurationGoal(
            positions=positions,
            name=name,
            tolerance=self.params.tolerance_rad,
            timeout_s=self.params.timeout_s,
        )
        return lambda: goal
