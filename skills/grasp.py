"""``grasp``: open, approach with the primitive, close, and check the grip.

The paper's pick-up: open the gripper; run the grasp primitive with whole-body
motion to a point ``approach_offset_m`` behind the object (along the approach
direction), then move straight to the grasp point (the detected centroid) with
the fixed sideways orientation (palm facing forward, fingers closing
horizontally); close with the grip force; verify from the gripper opening and the
finger contact forces. The opening measured once the grip has settled goes to the
blackboard, so later checks can tell a slip from a grasp that never held.

The primitive comes from the library, chosen by context (surface height, object
size) unless a name is given.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from common import SPEC_CONFIG
from primitives import DMPStepper
from primitives.errors import UnknownNameError
from skills.approach import sideways_orientation
from skills.context import RobotHandles
from skills.errors import SkillInputError
from skills.failure import FailureReason
from skills.grip import grip_problem
from skills.hand_motion import primitive_approach, straight_move
from skills.keys import GRASP_PLAN, GRASP_WIDTH, TARGET_POSE
from skills.plan_grasp import current_plan
from skills.primitive_choice import choose_motion, no_primitive_plan
from skills.sequenced import SequencedSkill
from skills.steps import CheckStep, GoalStep, Step, WaitStep
from skills.surface import target_surface
from skills.target import Target
from world.wholebody.goals import FollowMotionGoal
from world.wholebody.motion import MotionSource

__all__ = ("Grasp", "GraspParams")

#: The gripper counts as still when its opening changes less than this per tick [m].
_GRIP_STILL_M = 2e-4


@dataclass(frozen=True, slots=True, kw_only=True)
class GraspParams:
    """Parameters of ``grasp``.

    Attributes:
        primitive: a primitive name of the library, or ``auto`` to choose by
            context.
        approach_offset_m: the primitive ends this far behind the grasp point [m].
        approach_speed_mps: average hand speed along the primitive [m/s]; sets its
            duration from the distance.
        min_approach_s: shortest primitive duration [s].
        insert_speed_mps: peak hand speed of the final straight move [m/s].
        open_width_m: opening before the approach [m] (0.137 m is fully open); a
            grasp plan's pre-shape (``plan_grasp``) opens less.
        effort_N: grip force per finger [N] (``None``: the robot file's default).
        grip_settle_s: longest wait for the fingers to come to rest [s].
        min_width_m: an opening below this after closing means the gripper closed
            on nothing [m].
        min_contact_N: each finger must press with at least this force [N].
        tolerance_m: position tolerance of the motions [m].
        use_base: let the base join near singularity (eqs. 3-5).
        min_height_above_table_m: grasp no lower than this above the detected
            table top [m]; 0 grasps at the detected position as the paper did, a few
            centimetres keep the hand (which reaches 2 cm below the grasp point) off
            the table on low objects.
    """

    __pydantic_config__ = SPEC_CONFIG
    primitive: str = "auto"
    approach_offset_m: float = 0.10
    approach_speed_mps: float = 0.06
    min_approach_s: float = 2.5
    insert_speed_mps: float = 0.06
    open_width_m: float = 0.135
    effort_N: float | None = None
    grip_settle_s: float = 2.0
    min_width_m: float = 0.008
    min_contact_N: float = 0.5
    tolerance_m: float = 0.01
    use_base: bool = True
    min_height_above_table_m: float = 0.0


class Grasp(SequencedSkill[GraspParams]):
    """Pick up the target: open, primitive approach, straight insert, close, check."""

    Params = GraspParams
    INPUTS = MappingProxyType({"target": TARGET_POSE, "plan": GRASP_PLAN})
    OPTIONAL_INPUTS = frozenset({"plan"})
    OUTPUTS = MappingProxyType({"width": GRASP_WIDTH})
    REPR_PARAMS = ("primitive", "approach_offset_m")

    def on_robot_setup(self, robot: RobotHandles) -> None:
        """Check a named primitive exists and has x, y, z."""
        if self.params.primitive != "auto":
            try:
                robot.library.primitive(self.params.primitive).subset(("x", "y", "z"))
            except UnknownNameError as exc:
                raise SkillInputError(self.name, exc) from exc

    def plan(self) -> Sequence[Step]:
        """Open, approach, insert, close, verify: built from the target now.

        With a grasp plan for this target (``plan_grasp``), its approach gives the
        orientation, the grasp and approach points and the primitive; without one,
        the paper's sideways grasp at the detected position.
        """
        p = self.params
        target = self.read("target", Target)
        hsr = self.robot.hsr
        plan = current_plan(self, target)
        opening = p.open_width_m
        if plan is not None:
            motion: MotionSource | str = DMPStepper(
                self.robot.library.primitive(plan.primitive).subset(("x", "y", "z"))
            )
            grasp_point = np.array(plan.grasp_point_world)
            orientation = np.array(plan.orientation_world)
            pre_point = np.array(plan.approach_point_world)
            offset_m = float(np.linalg.norm(grasp_point - pre_point))
            # A hand pre-shaped between neighbours opens only as far as planned.
            if plan.open_width_m is not None:
                opening = plan.open_width_m
        else:
            motion = choose_motion(
                self.robot.library,
                "grasp",
                self.params.primitive,
                target,
                target_surface("auto", target, self.robot.hsr.spec),
            )
            grasp_point = np.array(target.position_world)
            grasp_point[2] = max(
                grasp_point[2], target.table_height_m + p.min_height_above_table_m
            )
            orientation = sideways_orientation(hsr.base_pose().yaw_rad)
            approach_dir = orientation[:, 2]  # the palm's z axis, horizontal forward
            pre_point = grasp_point - p.approach_offset_m * approach_dir
            offset_m = p.approach_offset_m
        if isinstance(motion, str):
            return no_primitive_plan(motion)

        def approach_goal() -> FollowMotionGoal:
            return primitive_approach(
                motion,
                self.robot.server,
                pre_point,
                speed_mps=p.approach_speed_mps,
                min_duration_s=p.min_approach_s,
                orientation_world=orientation,
                tolerance_m=p.tolerance_m,
                use_base=p.use_base,
            )

        def insert_goal() -> FollowMotionGoal:
            # Minimum-jerk peak speed is 1.875 x the mean speed.
            duration = max(1.0, 1.875 * offset_m / p.insert_speed_mps)
            return straight_move(
                grasp_point,
                duration_s=duration,
                orientation_world=orientation,
                tolerance_m=p.tolerance_m,
                use_base=p.use_base,
            )

        last_width = [math.nan]

        def grip_still() -> bool:
            width = hsr.gripper_width_m()
            still = abs(width - last_width[0]) < _GRIP_STILL_M
            last_width[0] = width
            return still

        def check_grip() -> str | None:
            problem = grip_problem(
                hsr, min_width_m=p.min_width_m, min_contact_N=p.min_contact_N
            )
            if problem is not None:
                return problem
            self.write("width", hsr.gripper_width_m())
            return None

        return (
            WaitStep(
                "open",
                lambda: hsr.command_gripper_width(opening),
                # within 5 %: from either side (a pre-shape may close the hand)
                until=lambda: abs(hsr.gripper_width_m() - opening) < 0.05 * opening,
                max_s=2.0,
            ),
            GoalStep("approach", approach_goal),
            GoalStep("insert", insert_goal),
            WaitStep(
                "close",
                lambda: hsr.grasp(p.effort_N),
                until=grip_still,
                min_s=0.4,
                max_s=p.grip_settle_s,
            ),
            CheckStep("verify grip", check_grip, FailureReason.MISSED_GRASP),
        )
