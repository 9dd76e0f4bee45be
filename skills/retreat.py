"""``retreat``: lift the hand, back the base away, fold the arm.

After a grasp the hand first rises straight up (so the object does not drag over
the table), then the base backs away from the table, then the arm goes to a safe
configuration for transport. After a place the same moves take the empty hand
away. Whether the object is still held is the job of the ``object_held``
condition that follows in the tree.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from common import SPEC_CONFIG
from skills.context import RobotHandles
from skills.hand_motion import straight_move
from skills.sequenced import SequencedSkill
from skills.steps import GoalStep, Step
from world.rotations import rotation_z
from world.wholebody.goals import ArmConfigurationGoal, BasePoseGoal, FollowMotionGoal

__all__ = ("Retreat", "RetreatParams")


@dataclass(frozen=True, slots=True, kw_only=True)
class RetreatParams:
    """Parameters of ``retreat``.

    Attributes:
        lift_m: the hand rises this much first [m] (0 skips it).
        lift_s: duration of the rise [s].
        back_m: the base then backs away this far [m] (0 skips it).
        configuration: the arm's final configuration (``configs/robots``).
        timeout_s: sim-time budget of each move [s].
    """

    __pydantic_config__ = SPEC_CONFIG
    lift_m: float = 0.05
    lift_s: float = 1.5
    back_m: float = 0.25
    configuration: str = "go"
    timeout_s: float = 20.0


class Retreat(SequencedSkill[RetreatParams]):
    """Lift, back away, and fold the arm to a safe configuration."""

    Params = RetreatParams
    REPR_PARAMS = ("lift_m", "back_m", "configuration")

    def on_robot_setup(self, robot: RobotHandles) -> None:
        """Check the final configuration exists."""
        robot.check_configurations(self.name, (self.params.configuration,))

    def plan(self) -> Sequence[Step]:
        """The moves, each built from the robot's state when it starts."""
        p = self.params
        robot = self.robot
        steps: list[Step] = []
        if p.lift_m > 0.0:

            def lift() -> FollowMotionGoal:
                here = robot.server.grasp_point_world()
                return straight_move(
                    here + np.array([0.0, 0.0, p.lift_m]),
                    duration_s=p.lift_s,
                    use_base=False,
                    timeout_s=p.timeout_s,
                )

            steps.append(GoalStep("lift", lift))
        if p.back_m > 0.0:

            def back() -> BasePoseGoal:
                pose = robot.hsr.base_pose()
                xy = np.array([pose.x_m, pose.y_m])
                xy -= p.back_m * rotation_z(pose.yaw_rad)[:2, 0]
                return BasePoseGoal(
                    x_m=float(xy[0]),
                    y_m=float(xy[1]),
                    yaw_rad=pose.yaw_rad,
                    timeout_s=p.timeout_s,
                )

            steps.append(GoalStep("back away", back))
        positions = {
            j: v
            for j, v in robot.hsr.configuration(p.configuration).items()
            if j in robot.hsr.commandable_joints
        }
        steps.append(
            GoalStep(
                f"to {p.configuration}",
                lambda: ArmConfigurationGoal(
                    positions=positions, name=p.configuration, timeout_s=p.timeout_s
                ),
            )
        )
        return steps
