"""``SerialChain``: one frame's pose and Jacobian on the control loop's path, compiled.

:class:`~world.robot.kinematics.HSRKinematics` asks Pinocchio for a frame's pose and
Jacobian; Pinocchio runs the forward kinematics of the whole model (sixteen joints:
the head, the fingers) to give the five columns of one frame. The control loop
needs one frame (the grasp point) a hundred times a second, and there the call
cost 20-30 us, most of it the pass over joints the frame does not depend on and the
Python around it (docs/speed.md). A :class:`SerialChain` is the frame's own chain,
read from the same Pinocchio model once (each joint's placement, its axis, which
independent joint drives it and with what ratio: the torso follows the lift), and
evaluated by one compiled call: a product of rigid transforms, the Jacobian's
columns from the joints' world axes and origins.

The formulas are Pinocchio's (a revolute joint is Rodrigues' rotation about its
axis, a prismatic one a translation along it; the Jacobian is
``LOCAL_WORLD_ALIGNED``, the frame origin's velocity in world axes); the products
run in another order, so a pose and a Jacobian agree with Pinocchio's to rounding,
not bitwise (``tests/world/test_chain.py``). Only joints that follow an independent
joint linearly are supported (the base, the arm, the head and the torso): a frame
on a finger is refused.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from world.robot.names import ARM_JOINTS, TORSO_JOINT, TORSO_LIFT_RATIO

if TYPE_CHECKING:
    from world.robot.kinematics import HSRKinematics

__all__ = ("SerialChain",)

FloatArray = NDArray[np.float64]

_PRISMATIC = {
    "JointModelPX": (1, 0, 0),
    "JointModelPY": (0, 1, 0),
    "JointModelPZ": (0, 0, 1),
}
_REVOLUTE = {
    "JointModelRX": (1, 0, 0),
    "JointModelRY": (0, 1, 0),
    "JointModelRZ": (0, 0, 1),
}


class SerialChain:
    """The pose and Jacobian of one frame from the independent joints' positions.

    Args:
        kinematics: the robot's Pinocchio model.
        frame: a link, site or alias name.
        joints: the Jacobian's columns, in order (independent joints).

    Raises:
        ValueError: the frame hangs on a joint that is not a linear function of
            one independent joint (a finger).
    """

    def __init__(
        self,
        kinematics: HSRKinematics,
        frame: str,
        joints: Sequence[str] = ARM_JOINTS,
    ) -> None:
        model = kinematics.model
        fid = kinematics.frame_id(frame)
        independent = kinematics.joint_names
        columns = {name: k for k, name in enumerate(joints)}
        placements: list[FloatArray] = []
        axes: list[tuple[float, ...]] = []
        revolute: list[bool] = []
        source: list[int] = []
        ratio: list[float] = []
        column: list[int] = []

        def add(
            M: pin.SE3, shortname: str, joint: Any, driver: str, scale: float
        ) -> None:
            axis: tuple[float, ...]
            if shortname in _PRISMATIC:
                axis, turns = _PRISMATIC[shortname], False
            elif shortname in _REVOLUTE:
                axis, turns = _REVOLUTE[shortname], True
            elif shortname == "JointModelRevoluteUnaligned":
                axis, turns = tuple(float(a) for a in joint.extract().axis), True
            elif shortname == "JointModelPrismaticUnaligned":
                axis, turns = tuple(float(a) for a in joint.extract().axis), False
            else:
                raise ValueError(f"{frame}: joint type {shortname} is not supported")
            placements.append(np.asarray(M.homogeneous, dtype=np.float64))
            axes.append(axis)
            revolute.append(turns)
            source.append(independent.index(driver))
            ratio.append(scale)
            column.append(columns.get(driver, -1))

        base = kinematics.joint_names[:3]
        for jid in list(model.supports[model.frames[fid].parentJoint])[1:]:
            joint = model.joints[jid]
            name = model.names[jid]
            M_parent = model.jointPlacements[jid]
            if joint.shortname() == "JointModelComposite":
                composite = joint.extract()
                if composite.nq != len(base):
                    raise ValueError(f"{frame}: a composite joint other than the base")
                for k, (sub, M_sub) in enumerate(
                    zip(composite.joints, composite.jointPlacements, strict=True)
                ):
                    M = M_parent * M_sub if k == 0 else M_sub
                    add(M, sub.shortname(), sub, base[k], 1.0)
                continue
            if name == TORSO_JOINT:
                add(M_parent, joint.shortname(), joint, ARM_JOINTS[0], TORSO_LIFT_RATIO)
            elif name in independent:
                add(M_parent, joint.shortname(), joint, name, 1.0)
            else:
                raise ValueError(
                    f"{frame} hangs on {name}, which follows no independent joint "
                    "linearly; use HSRKinematics.pose_and_jacobian"
                )
        self.frame = frame
        self.joints = tuple(joints)
        self._placements = np.ascontiguousarray(np.array(placements).reshape(-1, 4, 4))
        self._axes = np.ascontiguousarray(
            np.array(axes, dtype=np.float64).reshape(-1, 3)
        )
        self._revolute = np.array(revolute, dtype=np.bool_)
        self._source = np.array(source, dtype=np.int64)
        self._ratio = np.array(ratio, dtype=np.float64)
        self._column = np.array(column, dtype=np.int64)
        self._frame_placement = np.asarray(
            model.frames[fid].placement.homogeneous, dtype=np.float64
        ).copy()
        self._n_columns = len(self.joints)
        # Imported here: numba takes a while to import, and only a process that
        # runs the control loop needs it.
        from world.robot._chain_kernel import pose_and_jacobian_packed

        self._kernel = pose_and_jacobian_packed
        # The chain in two arrays for the control loop's call (the kernel's views).
        self._floats = np.concatenate(
            [
                self._placements.ravel(),
                self._axes.ravel(),
                self._ratio,
                self._frame_placement.ravel(),
            ]
        )
        self._ints = np.concatenate(
            [self._revolute.astype(np.int64), self._source, self._column]
        )

    @property
    def kernel_arguments(self) -> tuple[Any, ...]:
        """The chain as the compiled kernels take it (after the joint values).

        Returns:
            ``(placements, axes, revolute, source, ratio, column,
            frame_placement)``.
        """
        return (
            self._placements, self._axes, self._revolute, self._source,
            self._ratio, self._column, self._frame_placement,
        )  # fmt: skip

    def pose_and_jacobian(self, values: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The frame's pose and Jacobian at the independent joints' positions.

        Args:
            values: positions of ``kinematics.joint_names``, in that order.

        Returns:
            ``T_world_frame`` (4, 4) and ``J`` (6, len(joints)), as
            :meth:`HSRKinematics.pose_and_jacobian` gives them.
        """
        return self._kernel(values, self._floats, self._ints, self._n_columns)
