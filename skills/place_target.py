"""``place_target``: where to put the held object down, from where it was picked.

The place point is the pick-up point moved by an offset in the base frame (to the
side on the same table, say), at the same height above the surface, so the
object is set down the way it was held.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from py_trees.common import Status

from common import SPEC_CONFIG
from skills.context import RobotHandles, SkillContext
from skills.keys import PLACE_TARGET, TARGET_POSE
from skills.skill import Skill
from skills.target import Target
from world.rotations import rotation_z

__all__ = ("PlaceTarget", "PlaceTargetParams")


@dataclass(frozen=True, slots=True, kw_only=True)
class PlaceTargetParams:
    """Parameters of ``place_target``.

    Attributes:
        offset_m: (forward, left) offset from the pick-up point in the base frame
            [m].
    """

    __pydantic_config__ = SPEC_CONFIG
    offset_m: tuple[float, float] = (0.0, -0.15)


class PlaceTarget(Skill[PlaceTargetParams]):
    """Write the place target (one tick, never RUNNING)."""

    Params = PlaceTargetParams
    INPUTS = MappingProxyType({"picked": TARGET_POSE})
    OUTPUTS = MappingProxyType({"target": PLACE_TARGET})

    def on_setup(self, context: SkillContext) -> None:
        """Take the robot (for the base heading)."""
        self._robot: RobotHandles = context.require_robot(self.name)

    def update(self) -> Status:
        """Compute and write the place target."""
        picked = self.read("picked", Target)
        yaw = self._robot.hsr.base_pose().yaw_rad
        shift = rotation_z(yaw)[:2, :2] @ np.asarray(self.params.offset_m)
        position = np.array(picked.position_world)
        position[:2] += shift
        edge = None
        if picked.near_edge_world is not None:
            edge = np.array(picked.near_edge_world)
            edge[:2] += shift
        self.write(
            "target",
            Target(
                position_world=position,
                table_height_m=picked.table_height_m,
                size_m=picked.size_m,
                near_edge_world=edge,
            ),
        )
        self.feedback_message = f"place at {[round(float(v), 3) for v in position]}"
        return Status.SUCCESS
