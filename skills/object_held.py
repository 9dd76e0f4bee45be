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

from common import SPEC_CONFIG
from skills.conditions import Condition
from skills.context import RobotHandles, SkillContext
from skills.failure import FailureReason
from skills.grip import grip_problem
from skills.keys import GRASP_WIDTH

__all__ = ("ObjectHeld", "ObjectHeldParams")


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
        p = self.params
        hsr = self._robot.hsr
        problem = grip_problem(
            hsr, min_width_m=p.min_width_m, min_contact_N=p.min_contact_N
        )
        if problem is not None:
            return problem
        width = hsr.gripper_width_m()
        if self.has("width"):
            settled = self.read("width", float)
            if settled - width > p.max_closing_m:
                return (
                    f"opening {width * 1000:.1f} mm, {1000 * (settled - width):.1f} mm "
                    "narrower than when the grip settled"
                )
        return None

    def holds(self) -> bool:
        """Whether the gripper holds something now."""
        return self._problem() is None

    def explain(self) -> str:
        """The sensed facts behind a false condition."""
        return self._problem() or "holds"
