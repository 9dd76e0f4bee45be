"""``HSRKinematics``: a Pinocchio model of ``hsrb.xml`` with the torso mimic handled.

Pinocchio loads the same MJCF as MuJoCo (``pin.buildModelFromMJCF``): bodies become
frames named after the links, sites become frames (``grasp_point``,
``wrist_ft_sensor_frame``, ...). The base's three joints form one composite joint;
this class hides that and takes joint positions by name.

The torso is not independent: ``torso_lift_joint = 0.5 * arm_lift_joint``. Every
configuration built here applies it, and every Jacobian column of ``arm_lift_joint``
includes the torso's share (``J_lift + 0.5 * J_torso``), so a Jacobian of the camera
is right too.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from world.errors import UnknownNameError
from world.robot.names import (
    ARM_JOINTS,
    BASE_JOINTS,
    CAMERA_BODY,
    CAMERA_NAME,
    DISTAL_PAD_OFFSET_RAD,
    FINGER_JOINTS,
    GRIPPER_JOINT,
    HEAD_JOINTS,
    HSRB_MJCF,
    TORSO_JOINT,
    TORSO_LIFT_RATIO,
)

__all__ = ("HSRKinematics",)

#: Frame aliases: the camera's name means its optical frame (z forward, y down).
_ALIASES = {CAMERA_NAME: CAMERA_BODY}


class HSRKinematics:
    """Frame poses and Jacobians of the HSR, joints referred to by name.

    Args:
        mjcf: the robot file (default ``world/assets/hsrb/hsrb.xml``).

    Attributes:
        mjcf: the robot file it was built from.
        model: the Pinocchio model.
        joint_names: the independent joints this class takes (base, arm, head,
            gripper); the torso and finger joints follow them.
    """

    def __init__(self, mjcf: Path = HSRB_MJCF) -> None:
        self.mjcf = Path(mjcf)
        self.model: pin.Model = pin.buildModelFromMJCF(str(mjcf))
        self._data = self.model.createData()
        self.joint_names: tuple[str, ...] = (
            *BASE_JOINTS,
            *ARM_JOINTS,
            *HEAD_JOINTS,
            GRIPPER_JOINT,
        )
        self._q_index: dict[str, int] = {}
        self._v_index: dict[str, int] = {}
        base_joint = self.model.joints[1]  # the composite odom_x, odom_y, odom_t
        if base_joint.nq != len(BASE_JOINTS):
            raise RuntimeError(f"{mjcf}: expected a 3-dof composite base joint first")
        for k, name in enumerate(BASE_JOINTS):
            self._q_index[name] = base_joint.idx_q + k
            self._v_index[name] = base_joint.idx_v + k
        for name in (
            *ARM_JOINTS,
            *HEAD_JOINTS,
            GRIPPER_JOINT,
            TORSO_JOINT,
            *FINGER_JOINTS,
        ):
            jid = self.model.getJointId(name)
            joint = self.model.joints[jid]
            self._q_index[name] = joint.idx_q
            self._v_index[name] = joint.idx_v
        self._frame_ids = {f.name: i for i, f in enumerate(self.model.frames)}
        # The vector path (configuration_vector): where each independent joint,
        # the torso and the fingers sit in q.
        self._vector_index = {name: k for k, name in enumerate(self.joint_names)}
        self._q_independent = np.array(
            [self._q_index[n] for n in self.joint_names], dtype=np.intp
        )
        self._lift_at = self.joint_names.index(ARM_JOINTS[0])
        self._hand_at = self.joint_names.index(GRIPPER_JOINT)
        self._q_torso = self._q_index[TORSO_JOINT]
        left_prox, left_dist, right_prox, right_dist = FINGER_JOINTS
        self._q_proximal = np.array(
            [self._q_index[left_prox], self._q_index[right_prox]], dtype=np.intp
        )
        self._q_distal = np.array(
            [self._q_index[left_dist], self._q_index[right_dist]], dtype=np.intp
        )
        self._column_cache: dict[tuple[str, ...], tuple[list[int], int | None]] = {}

    @property
    def frame_names(self) -> tuple[str, ...]:
        """Every frame this class can pose (links, sites, the camera alias)."""
        return tuple(sorted({*self._frame_ids, *_ALIASES}))

    def configuration(self, positions: Mapping[str, float]) -> NDArray[np.float64]:
        """Pinocchio configuration from joint positions by name.

        Args:
            positions: values of any of :attr:`joint_names` [m or rad]; missing
                joints are 0. The torso is set to 0.5 * ``arm_lift_joint``; the
                finger joints follow ``hand_motor_joint``.

        Returns:
            ``q``, shape ``(model.nq,)``.

        Raises:
            UnknownNameError: a name that is not an independent joint.
        """
        return self.configuration_vector(self.joint_vector(positions))

    def joint_vector(self, positions: Mapping[str, float]) -> NDArray[np.float64]:
        """Joint positions by name as one array in the order of :attr:`joint_names`.

        Args:
            positions: values of any of :attr:`joint_names`; missing joints are 0.

        Returns:
            ``(len(joint_names),)``, what :meth:`configuration_vector` takes.

        Raises:
            UnknownNameError: a name that is not an independent joint.
        """
        values = np.zeros(len(self.joint_names))
        for name, value in positions.items():
            at = self._vector_index.get(name)
            if at is None:
                raise UnknownNameError("joint", name, self.joint_names)
            values[at] = value
        return values

    def configuration_vector(self, values: NDArray[np.float64]) -> NDArray[np.float64]:
        """Pinocchio configuration from the independent joints' positions in order.

        The same ``q`` as :meth:`configuration` gives for the same positions, by
        index arrays instead of names (the control loop's path).

        Args:
            values: positions of :attr:`joint_names`, in that order
                ``(len(joint_names),)`` [m or rad].

        Returns:
            ``q``, shape ``(model.nq,)``.

        Raises:
            ValueError: ``values`` has the wrong shape.
        """
        if values.shape != self._q_independent.shape:
            raise ValueError(
                f"expected {len(self.joint_names)} positions "
                f"({', '.join(self.joint_names)}), got shape {values.shape}"
            )
        q = np.zeros(self.model.nq)
        q[self._q_independent] = values
        q[self._q_torso] = TORSO_LIFT_RATIO * values[self._lift_at]
        hand = values[self._hand_at]
        q[self._q_proximal] = hand
        q[self._q_distal] = -hand + DISTAL_PAD_OFFSET_RAD
        return q

    def frame_id(self, frame: str) -> int:
        """Pinocchio frame id of a link, site or alias name."""
        name = _ALIASES.get(frame, frame)
        try:
            return self._frame_ids[name]
        except KeyError:
            raise UnknownNameError("frame", frame, self.frame_names) from None

    def frame_pose(self, frame: str, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """Pose of ``frame`` in the world (odometry) frame.

        Args:
            frame: a link, site or alias name (``grasp_point``, ``hand_palm_link``,
                ``head_rgbd_sensor``, ...).
            q: a configuration from :meth:`configuration`.

        Returns:
            ``T_world_frame``, shape (4, 4).
        """
        fid = self.frame_id(frame)
        pin.framesForwardKinematics(self.model, self._data, q)
        return np.asarray(self._data.oMf[fid].homogeneous).copy()

    def placement(self, frame: str, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """Pose of one frame, as :meth:`frame_pose`, placing only that frame.

        Args:
            frame: a link, site or alias name.
            q: a configuration from :meth:`configuration`.

        Returns:
            ``T_world_frame``, shape (4, 4).
        """
        fid = self.frame_id(frame)
        pin.forwardKinematics(self.model, self._data, q)
        return np.asarray(
            pin.updateFramePlacement(self.model, self._data, fid).homogeneous
        )

    def frame_jacobian(
        self,
        frame: str,
        q: NDArray[np.float64],
        joints: Sequence[str] = ARM_JOINTS,
    ) -> NDArray[np.float64]:
        """Jacobian of ``frame`` with respect to the named joints.

        Args:
            frame: a link, site or alias name.
            q: a configuration from :meth:`configuration`.
            joints: the columns, in order (any of :attr:`joint_names`).

        Returns:
            ``J``, shape (6, len(joints)): rows are the linear then the angular
            velocity of the frame's origin in world-aligned axes
            (``LOCAL_WORLD_ALIGNED``), per unit joint velocity. The
            ``arm_lift_joint`` column includes the torso that follows it.
        """
        fid = self.frame_id(frame)
        J_full = pin.computeFrameJacobian(
            self.model, self._data, q, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )
        columns = []
        for name in joints:
            if name not in self.joint_names:
                raise UnknownNameError("joint", name, self.joint_names)
            col = J_full[:, self._v_index[name]].copy()
            if name == ARM_JOINTS[0]:
                col += TORSO_LIFT_RATIO * J_full[:, self._v_index[TORSO_JOINT]]
            columns.append(col)
        return np.column_stack(columns) if columns else np.zeros((6, 0))

    def pose_and_jacobian(
        self,
        frame: str,
        q: NDArray[np.float64],
        joints: Sequence[str] = ARM_JOINTS,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Pose and Jacobian of ``frame`` from one kinematics pass (controller path).

        Args:
            frame: a link, site or alias name.
            q: a configuration from :meth:`configuration`.
            joints: the Jacobian's columns, in order.

        Returns:
            ``T_world_frame`` (4, 4) and ``J`` (6, len(joints)), as
            :meth:`frame_pose` and :meth:`frame_jacobian` give them.
        """
        fid = self.frame_id(frame)
        columns, lift = self._columns(tuple(joints))
        # computeFrameJacobian runs the forward kinematics itself; the frame's
        # placement then costs one product, not a pass over every frame.
        J_full = pin.computeFrameJacobian(
            self.model, self._data, q, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )
        jac = J_full[:, columns]
        if lift is not None:
            jac[:, lift] += TORSO_LIFT_RATIO * J_full[:, self._v_index[TORSO_JOINT]]
        placement = pin.updateFramePlacement(self.model, self._data, fid)
        return np.asarray(placement.homogeneous).copy(), jac

    def _columns(self, joints: tuple[str, ...]) -> tuple[list[int], int | None]:
        cached = self._column_cache.get(joints)
        if cached is None:
            for name in joints:
                if name not in self.joint_names:
                    raise UnknownNameError("joint", name, self.joint_names)
            lift = joints.index(ARM_JOINTS[0]) if ARM_JOINTS[0] in joints else None
            cached = ([self._v_index[n] for n in joints], lift)
            self._column_cache[joints] = cached
        return cached
