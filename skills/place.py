"""``place``: set the held object down at the place target and check it stands.

The place primitive (from the library, chosen by context; the library may give
the grasp approach: one primitive, two skills) brings the object above the place
point; a straight move lowers it; the gripper opens; the hand withdraws straight
back; then the head looks at the place point and perception checks that an object
stands there about as tall as the one that was picked up. Not finding it, or
finding it much lower, is ``knocked_over``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from common import SPEC_CONFIG
from primitives import PrimitiveContext
from primitives.errors import NoMatchingPrimitiveError
from skills.failure import FailureReason
from skills.grasp import grasp_orientation
from skills.keys import PLACE_TARGET
from skills.sequenced import SequencedSkill
from skills.steps import CheckStep, GoalStep, Step, WaitStep
from skills.target import Target
from world.linear_motion import LinearMotion
from world.names import BASE_JOINTS, HEAD_JOINTS
from world.perception import Detection, head_angles_to_look_at
from world.wholebody_goals import FollowMotionGoal

__all__ = ("Place", "PlaceParams")

#: The head counts as still below this joint speed [rad/s].
_HEAD_STILL_RADPS = 0.02


@dataclass(frozen=True, slots=True, kw_only=True)
class PlaceParams:
    """Parameters of ``place``.

    Attributes:
        primitive: a primitive name of the library, or ``auto``.
        above_m: the primitive ends this far above the place point [m].
        approach_speed_mps: average hand speed along the primitive [m/s].
        min_approach_s: shortest primitive duration [s].
        lower_s: duration of the straight move down [s].
        release_s: time for the gripper to open [s].
        open_width_m: opening to release [m].
        withdraw_m: the hand backs away this far along the approach axis [m].
        withdraw_s: duration of the withdrawal [s].
        min_standing_ratio: the object must look at least this share of its
            picked-up height to count as standing [-].
        max_offset_m: and be this close (horizontally) to the place point [m].
        tolerance_m: position tolerance of the motions [m].
    """

    __pydantic_config__ = SPEC_CONFIG
    primitive: str = "auto"
    above_m: float = 0.03
    approach_speed_mps: float = 0.06
    min_approach_s: float = 2.5
    lower_s: float = 1.5
    release_s: float = 1.0
    open_width_m: float = 0.135
    withdraw_m: float = 0.12
    withdraw_s: float = 2.0
    min_standing_ratio: float = 0.7
    max_offset_m: float = 0.08
    tolerance_m: float = 0.01


class Place(SequencedSkill[PlaceParams]):
    """Put the held object down at the place target and check it stands."""

    Params = PlaceParams
    INPUTS = MappingProxyType({"target": PLACE_TARGET})
    REPR_PARAMS = ("primitive", "above_m")

    def plan(self) -> Sequence[Step]:
        """Approach, lower, release, withdraw, look, verify."""
        p = self.params
        robot = self.robot
        hsr = robot.hsr
        target = self.read("target", Target)
        try:
            dmp = (
                robot.library.primitive(p.primitive)
                if p.primitive != "auto"
                else robot.library.select(
                    "place",
                    PrimitiveContext(
                        surface_height_m=target.table_height_m,
                        object_height_m=float(target.size_m[2]),
                        object_size_m=float(np.max(target.size_m)),
                    ),
                ).dmp
            )
        except NoMatchingPrimitiveError as exc:
            message = str(exc)
            return (
                CheckStep(
                    "choose primitive", lambda: message, FailureReason.NO_PRIMITIVE
                ),
            )
        motion = dmp.subset(("x", "y", "z")).stepper()
        place_point = np.array(target.position_world)
        above = place_point + np.array([0.0, 0.0, p.above_m])
        orientation = grasp_orientation(hsr.base_pose().yaw_rad)
        back_dir = -orientation[:, 2]

        def approach() -> FollowMotionGoal:
            distance = float(np.linalg.norm(above - robot.server.grasp_point_world()))
            return FollowMotionGoal(
                motion=motion,
                goal_world=above,
                duration_s=max(p.min_approach_s, distance / p.approach_speed_mps),
                orientation_world=orientation,
                tolerance_m=p.tolerance_m,
            )

        def lower() -> FollowMotionGoal:
            return FollowMotionGoal(
                motion=LinearMotion(),
                goal_world=place_point,
                duration_s=p.lower_s,
                orientation_world=orientation,
                tolerance_m=p.tolerance_m,
                use_base=False,
            )

        def withdraw() -> FollowMotionGoal:
            here = robot.server.grasp_point_world()
            return FollowMotionGoal(
                motion=LinearMotion(),
                goal_world=here + p.withdraw_m * back_dir,
                duration_s=p.withdraw_s,
                orientation_world=orientation,
                tolerance_m=p.tolerance_m,
                use_base=False,
            )

        def look() -> None:
            pose = hsr.base_pose()
            positions = dict(hsr.joint_state().positions)
            positions.update(
                dict(zip(BASE_JOINTS, (pose.x_m, pose.y_m, pose.yaw_rad), strict=True))
            )
            angles = head_angles_to_look_at(robot.kinematics, positions, place_point)
            hsr.command_head(angles.pan_rad, angles.tilt_rad)

        def head_still() -> bool:
            speeds = hsr.joint_velocities(HEAD_JOINTS)
            return bool(max(abs(float(v)) for v in speeds) < _HEAD_STILL_RADPS)

        perception = robot.perception.with_params(
            dataclasses.replace(robot.perception.params, correction="extent")
        )

        def standing() -> str | None:
            result = perception.detect(hsr.rgbd(), rng=self.context.rng)
            if not isinstance(result, Detection):
                return f"nothing found where the object was put ({result.message})"
            offset = float(
                np.linalg.norm(result.box.center_world[:2] - place_point[:2])
            )
            height = float(result.box.size_m[2])
            expected = float(target.size_m[2])
            if offset > p.max_offset_m:
                return f"the nearest object is {offset:.3f} m from the place point"
            if height < p.min_standing_ratio * expected:
                return (
                    f"it looks {height * 1000:.0f} mm tall, it was "
                    f"{expected * 1000:.0f} mm when picked up"
                )
            return None

        return (
            GoalStep("approach", approach),
            GoalStep("lower", lower),
            WaitStep(
                "release",
                lambda: hsr.command_gripper_width(p.open_width_m),
                min_s=p.release_s,
                max_s=p.release_s,
            ),
            GoalStep("withdraw", withdraw),
            WaitStep("look", look, until=head_still, min_s=0.3, max_s=1.5),
            CheckStep("verify standing", standing, FailureReason.KNOCKED_OVER),
        )
