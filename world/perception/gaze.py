"""Pointing the head: pan and tilt that put a world point on the optical axis.

The robot looks at the table before it detects. The angles come from the robot's
own kinematics (:class:`world.HSRKinematics`, the same model the real robot's
software has): Newton's method on the target's normalised image coordinates
``(x / z, y / z)`` in the optical frame, with a finite-difference Jacobian in pan
and tilt, clipped to the joint limits.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from world.robot.hsr import HSR
from world.robot.kinematics import HSRKinematics
from world.robot.names import BASE_JOINTS, CAMERA_NAME, HEAD_JOINTS

__all__ = ("HeadAngles", "head_angles_to_look_at", "look_at")

#: Finite-difference step of the Jacobian [rad].
_STEP_RAD = 1e-6
#: Newton iterations; the map is nearly linear, 3-4 reach 1e-9 rad.
_ITERATIONS = 12
#: Stop when the target is this close to the optical axis [rad].
_TOLERANCE_RAD = 1e-9


@dataclass(frozen=True, slots=True, kw_only=True)
class HeadAngles:
    """A head configuration and how well it points at its target.

    Attributes:
        pan_rad: ``head_pan_joint`` [rad].
        tilt_rad: ``head_tilt_joint`` [rad] (negative looks down).
        off_axis_rad: angle between the optical axis and the target left after
            clipping to the joint limits [rad] (0 when reachable).
    """

    pan_rad: float
    tilt_rad: float
    off_axis_rad: float


def head_angles_to_look_at(
    kinematics: HSRKinematics,
    joint_positions: Mapping[str, float],
    target_world: ArrayLike,
    *,
    pan_limits_rad: tuple[float, float] = (-math.pi, math.pi),
    tilt_limits_rad: tuple[float, float] = (-math.pi / 2, math.pi / 2),
) -> HeadAngles:
    """Pan and tilt that centre ``target_world`` in the head camera.

    Args:
        kinematics: the robot model.
        joint_positions: base (``odom_x``, ``odom_y``, ``odom_t``), arm and head
            joints by name [m or rad]; the head joints are the initial guess.
        target_world: the point to look at, (3,) [m].
        pan_limits_rad: ``head_pan_joint`` range [rad].
        tilt_limits_rad: ``head_tilt_joint`` range [rad].

    Returns:
        The angles, within the limits.
    """
    target = np.asarray(target_world, dtype=np.float64).reshape(3)
    q_named = dict(joint_positions)
    x = np.array([q_named.get(HEAD_JOINTS[0], 0.0), q_named.get(HEAD_JOINTS[1], 0.0)])
    low = np.array([pan_limits_rad[0], tilt_limits_rad[0]])
    high = np.array([pan_limits_rad[1], tilt_limits_rad[1]])
    x = np.clip(x, low, high)

    def error(angles: NDArray[np.float64]) -> NDArray[np.float64]:
        q_named[HEAD_JOINTS[0]], q_named[HEAD_JOINTS[1]] = (
            float(angles[0]),
            float(angles[1]),
        )
        T = kinematics.frame_pose(CAMERA_NAME, kinematics.configuration(q_named))
        p = T[:3, :3].T @ (target - T[:3, 3])
        if p[2] <= 1e-9:  # behind the camera: steer towards the front
            p = np.array([p[0], p[1], 1e-9])
        return np.array([p[0] / p[2], p[1] / p[2]])

    for _ in range(_ITERATIONS):
        e = error(x)
        if float(np.max(np.abs(e))) < _TOLERANCE_RAD:
            break
        J = np.column_stack(
            [(error(x + _STEP_RAD * np.eye(2)[k]) - e) / _STEP_RAD for k in range(2)]
        )
        x = np.clip(x - np.linalg.lstsq(J, e, rcond=None)[0], low, high)
    e = error(x)
    return HeadAngles(
        pan_rad=float(x[0]),
        tilt_rad=float(x[1]),
        off_axis_rad=float(math.atan(math.hypot(e[0], e[1]))),
    )


def look_at(hsr: HSR, kinematics: HSRKinematics, target_world: ArrayLike) -> HeadAngles:
    """Command the head to look at a world point (the head then moves there).

    Args:
        hsr: the robot interface (joint states, odometry, head commands).
        kinematics: the robot model.
        target_world: the point to look at, (3,) [m].

    Returns:
        The commanded angles; the caller advances the sim until the head settles.
    """
    base = hsr.base_pose()
    positions = dict(hsr.joint_state().positions)
    positions.update(
        {
            BASE_JOINTS[0]: base.x_m,
            BASE_JOINTS[1]: base.y_m,
            BASE_JOINTS[2]: base.yaw_rad,
        }
    )
    angles = head_angles_to_look_at(
        kinematics,
        positions,
        target_world,
        pan_limits_rad=hsr.joint_limits(HEAD_JOINTS[0]),
        tilt_limits_rad=hsr.joint_limits(HEAD_JOINTS[1]),
    )
    hsr.command_head(angles.pan_rad, angles.tilt_rad)
    return angles
