"""``align``: drive the base so the target sits in front of the arm.

The HSR's arm is mounted 0.078 m left of the base's centre, so the base moves
sideways until the target is on the shoulder's line, and forwards or backwards
until the target is at the working distance for its surface. The base never
comes closer to the table's near edge (as seen by ``detect``) than
``min_edge_distance_m``; a target beyond the working distance is then left for
the whole-body motion to reach, as in the paper's experiment. The heading does
not change.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from common import SPEC_CONFIG
from skills.keys import TARGET_POSE
from skills.sequenced import SequencedSkill
from skills.steps import GoalStep, Step
from skills.surface import SurfaceChoice, target_surface
from skills.target import Target
from world.rotations import rotation_z
from world.wholebody.goals import BasePoseGoal

__all__ = ("Align", "AlignParams")


@dataclass(frozen=True, slots=True, kw_only=True)
class AlignParams:
    """Parameters of ``align``.

    Attributes:
        surface: ``auto`` (from the detected table height), ``high`` or ``low``.
        reach_high_m: working distance of the target ahead of the base centre on a
            high surface [m].
        reach_low_m: the same on a low surface [m] (the arm tips past horizontal
            there and reaches less far in front of itself).
        lateral_offset_m: the shoulder's offset to the left of the base centre [m].
        min_edge_distance_m: closest the base centre may come to the near edge [m].
        tolerance_m: position tolerance of the base goal [m].
        timeout_s: sim-time budget of the base goal [s].
    """

    __pydantic_config__ = SPEC_CONFIG
    surface: SurfaceChoice = "auto"
    reach_high_m: float = 0.60
    reach_low_m: float = 0.66
    lateral_offset_m: float = 0.078
    min_edge_distance_m: float = 0.40
    tolerance_m: float = 0.01
    timeout_s: float = 30.0


class Align(SequencedSkill[AlignParams]):
    """Move the base (x, y only) so the target is in front of the shoulder."""

    Params = AlignParams
    INPUTS = MappingProxyType({"target": TARGET_POSE})
    REPR_PARAMS = ("surface", "reach_high_m", "reach_low_m")

    def plan(self) -> Sequence[Step]:
        """One base goal, computed from the target and the odometry now."""
        target = self.read("target", Target)
        return (GoalStep("drive", lambda: self._goal(target)),)

    def _goal(self, target: Target) -> BasePoseGoal:
        p = self.params
        pose = self.robot.hsr.base_pose()
        R = rotation_z(pose.yaw_rad)
        base_xy = np.array([pose.x_m, pose.y_m])
        in_base = R[:2, :2].T @ (target.position_world[:2] - base_xy)
        cls = target_surface(p.surface, target, self.robot.hsr.spec)
        reach = p.reach_low_m if cls == "low" else p.reach_high_m
        forward = float(in_base[0] - reach)
        if target.near_edge_world is not None:
            edge = float((R[:2, :2].T @ (target.near_edge_world[:2] - base_xy))[0])
            forward = min(forward, edge - p.min_edge_distance_m)
        else:
            forward = min(forward, 0.0)  # edge unseen: never drive towards it
        sideways = float(in_base[1] - p.lateral_offset_m)
        goal_xy = base_xy + R[:2, :2] @ np.array([forward, sideways])
        return BasePoseGoal(
            x_m=float(goal_xy[0]),
            y_m=float(goal_xy[1]),
            yaw_rad=pose.yaw_rad,
            tolerance_m=p.tolerance_m,
            tolerance_rad=math.radians(1.0),
            timeout_s=p.timeout_s,
        )
