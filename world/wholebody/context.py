"""``ExecutorContext``: what every goal executor needs, handed over explicitly.

The whole-body server builds one context and gives it to each executor it
creates; an executor senses and acts only through these handles, never through
the server (:mod:`world.wholebody.executor`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from world.robot.chain import SerialChain
from world.robot.kinematics import HSRKinematics
from world.robot.names import ARM_JOINTS, BASE_JOINTS, GRASP_SITE
from world.wholebody.ik import DampingParams, WDLSSolver
from world.wholebody.params import WholeBodyParams
from world.wholebody.reach import ReachCheck

if TYPE_CHECKING:
    # Type-only: importing HSR at run time would close an import cycle (the
    # robot's spec imports world.wholebody.params).
    from world.robot.hsr import HSR

__all__ = ("ARM_IN_VECTOR", "BASE_YAW_IN_VECTOR", "ExecutorContext")

#: Where the arm joints sit in a :meth:`ExecutorContext.joint_vector` reading (the
#: kinematics' ``joint_names``: base, arm, head, gripper).
ARM_IN_VECTOR = slice(3, 3 + len(ARM_JOINTS))
#: Where the base's heading (``odom_t``) sits in the same reading.
BASE_YAW_IN_VECTOR = 2

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class ExecutorContext:
    """The robot, its model and the control settings, shared by all executors.

    Build it with :meth:`for_robot`. The arrays are read-only and ordered as
    :data:`world.robot.names.ARM_JOINTS`.

    Attributes:
        hsr: the robot interface: the only way an executor senses and acts.
        kinematics: the robot's Pinocchio model.
        params: control parameters.
        solver: WDLS on the 6-D grasp-point task over the arm joints, with the
            parameters' task and joint weights and damping (stateless).
        reach: the offline reach check on the same model.
        grasp_chain: the grasp point's own chain on the same model, compiled (the
            control loop's pose and Jacobian; :mod:`world.robot.chain`).
        joint_limits: position limits (lower, upper) per arm joint [m or rad].
        lower: lower position limits of the arm joints, (5,) [m or rad].
        upper: upper position limits of the arm joints, (5,) [m or rad].
        velocity_limit: speed limits of the arm joints, (5,) [m/s or rad/s].
    """

    hsr: HSR
    kinematics: HSRKinematics
    params: WholeBodyParams
    solver: WDLSSolver
    reach: ReachCheck
    grasp_chain: SerialChain
    joint_limits: Mapping[str, tuple[float, float]]
    lower: FloatArray
    upper: FloatArray
    velocity_limit: FloatArray

    @classmethod
    def for_robot(
        cls, hsr: HSR, params: WholeBodyParams, kinematics: HSRKinematics
    ) -> ExecutorContext:
        """Read the arm's limits and build the solver and the reach check.

        Args:
            hsr: the robot interface.
            params: control parameters.
            kinematics: the robot's Pinocchio model.

        Returns:
            The context.
        """
        if (
            kinematics.joint_names[ARM_IN_VECTOR] != ARM_JOINTS
            or kinematics.joint_names[BASE_YAW_IN_VECTOR] != BASE_JOINTS[2]
        ):
            raise ValueError(
                f"the kinematics' joints {kinematics.joint_names} do not have the arm "
                f"at {ARM_IN_VECTOR} and the heading at {BASE_YAW_IN_VECTOR}"
            )
        limits = {j: hsr.joint_limits(j) for j in ARM_JOINTS}
        joint_weights = np.array([params.joint_weights.get(j, 1.0) for j in ARM_JOINTS])
        solver = WDLSSolver(
            6,
            len(ARM_JOINTS),
            task_weights=np.asarray(params.task_weights, dtype=np.float64),
            joint_weights=joint_weights,
            damping=DampingParams(
                lambda_max=params.damping_lambda_max, epsilon=params.damping_epsilon
            ),
        )
        return cls(
            hsr=hsr,
            kinematics=kinematics,
            params=params,
            solver=solver,
            reach=ReachCheck(kinematics, limits),
            grasp_chain=SerialChain(kinematics, GRASP_SITE, ARM_JOINTS),
            joint_limits=MappingProxyType(limits),
            lower=_read_only([limits[j][0] for j in ARM_JOINTS]),
            upper=_read_only([limits[j][1] for j in ARM_JOINTS]),
            velocity_limit=_read_only([hsr.velocity_limit(j) for j in ARM_JOINTS]),
        )

    def positions(self) -> dict[str, float]:
        """The joint positions now: arm, head, gripper and the base's odometry.

        Returns:
            Position by joint name [m or rad]; the base as ``odom_x``, ``odom_y``,
            ``odom_t``.
        """
        names = self.kinematics.joint_names
        return dict(zip(names, self.joint_vector().tolist(), strict=True))

    def joint_vector(self) -> FloatArray:
        """The positions of :meth:`positions` as one array (the control loop's read).

        The order is the kinematics' ``joint_names``: base, arm, head, gripper.

        Returns:
            ``(len(kinematics.joint_names),)`` [m or rad].
        """
        return self.hsr.joint_positions(self.kinematics.joint_names)

    def grasp_point_at(self, values: FloatArray) -> tuple[FloatArray, FloatArray]:
        """:meth:`grasp_point` from a :meth:`joint_vector` reading.

        Args:
            values: positions in the order of ``kinematics.joint_names``.

        Returns:
            The pose in the world frame (4, 4) and the Jacobian (6, 5) over the arm
            joints, from the compiled chain (Pinocchio's to rounding).
        """
        return self.grasp_chain.pose_and_jacobian(values)

    def grasp_point_pose(self) -> FloatArray:
        """Where the grasp point is now (4, 4), from the compiled chain."""
        return self.grasp_point_pose_at(self.joint_vector())

    def grasp_point_pose_at(self, values: FloatArray) -> FloatArray:
        """The grasp point's pose (4, 4) at a :meth:`joint_vector` reading."""
        return self.grasp_chain.pose_and_jacobian(values)[0]

    def grasp_point(
        self, positions: Mapping[str, float]
    ) -> tuple[FloatArray, FloatArray]:
        """The grasp point's pose and arm Jacobian at ``positions``.

        Args:
            positions: joint positions by name, as :meth:`positions` gives them.

        Returns:
            The pose in the world frame (4, 4) and the Jacobian (6, 5) over the arm
            joints.
        """
        return self.grasp_point_at(self.kinematics.joint_vector(positions))


def _read_only(values: list[float]) -> FloatArray:
    array = np.array(values)
    array.setflags(write=False)
    return array
