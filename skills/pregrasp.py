"""``pregrasp``: the arm to the named pregrasp configuration of the surface.

As in the paper, one pregrasp configuration per surface (a lower one for low
surfaces), chosen here from the detected table height rather than from a scene
name the robot could not know. The joints move together (one minimum-jerk profile)
so the hand does not sweep through the table.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from types import MappingProxyType

from common import SPEC_CONFIG
from skills.context import RobotHandles
from skills.errors import SkillSetupError
from skills.keys import TARGET_POSE
from skills.sequenced import SequencedSkill
from skills.steps import GoalStep, Step
from skills.surface import SurfaceChoice, surface_class
from skills.target import Target
from world.errors import UnknownNameError
from world.wholebody_goals import ArmConfigurationGoal

__all__ = ("Pregrasp", "PregraspParams")


@dataclass(frozen=True, slots=True, kw_only=True)
class PregraspParams:
    """Parameters of ``pregrasp``.

    Attributes:
        surface: ``auto`` (from the detected table height), ``high`` or ``low``.
        low_surface_below_m: surfaces lower than this are low [m].
        high: configuration for high surfaces (``configs/robots/hsrb.yaml``).
        low: configuration for low surfaces.
        tolerance_rad: joint tolerance [rad or m].
        timeout_s: sim-time budget [s].
    """

    __pydantic_config__ = SPEC_CONFIG
    surface: SurfaceChoice = "auto"
    low_surface_below_m: float = 0.55
    high: str = "pregrasp_high"
    low: str = "pregrasp_low"
    tolerance_rad: float = 0.01
    timeout_s: float = 20.0


class Pregrasp(SequencedSkill[PregraspParams]):
    """Move the arm to the pregrasp configuration for the target's surface."""

    Params = PregraspParams
    INPUTS = MappingProxyType({"target": TARGET_POSE})
    REPR_PARAMS = ("surface", "high", "low")

    def on_robot_setup(self, robot: RobotHandles) -> None:
        """Check both configurations exist in the robot file."""
        for name in (self.params.high, self.params.low):
            try:
                robot.hsr.configuration(name)
            except UnknownNameError as exc:
                raise SkillSetupError(self.name, str(exc)) from exc

    def plan(self) -> Sequence[Step]:
        """One configuration goal for the target's surface class."""
        target = self.read("target", Target)
        p = self.params
        cls = surface_class(p.surface, target.table_height_m, p.low_surface_below_m)
        name = p.low if cls == "low" else p.high
        positions = {
            j: v
            for j, v in self.robot.hsr.configuration(name).items()
            if j in self.robot.hsr.commandable_joints
        }
        goal = ArmConfigurationGoal(
            positions=positions,
            name=name,
            tolerance=p.tolerance_rad,
            timeout_s=p.timeout_s,
        )
        return (GoalStep(f"to {name}", lambda: goal),)
