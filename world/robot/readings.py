"""Sensor readings of the robot-side interface: frozen values with units and frames."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ("BasePose", "FingerContactForces", "JointState", "RGBDFrame", "Wrench")


@dataclass(frozen=True, slots=True, kw_only=True)
class JointState:
    """Joint positions and velocities at one instant.

    Attributes:
        time_s: sim time of the reading [s].
        positions: by joint name [m or rad].
        velocities: by joint name [m/s or rad/s].
    """

    time_s: float
    positions: Mapping[str, float]
    velocities: Mapping[str, float]


@dataclass(frozen=True, slots=True, kw_only=True)
class BasePose:
    """Base pose in the odometry (world) frame.

    Attributes:
        x_m, y_m: position of ``base_link`` [m].
        yaw_rad: heading [rad], unwrapped (continuous, not limited to +-pi).
    """

    x_m: float
    y_m: float
    yaw_rad: float

    @property
    def T_world_base(self) -> NDArray[np.float64]:
        """The pose as a (4, 4) homogeneous transform."""
        c, s = np.cos(self.yaw_rad), np.sin(self.yaw_rad)
        T = np.eye(4)
        T[:2, :2] = [[c, -s], [s, c]]
        T[0, 3], T[1, 3] = self.x_m, self.y_m
        return T


@dataclass(frozen=True, slots=True, kw_only=True)
class Wrench:
    """Force and torque of the wrist sensor, in ``wrist_ft_sensor_frame``.

    The reading is the wrench the arm side exerts on the hand side
    (``wrist_roll_link`` and below, with any held object) through the sensor, about
    the sensor origin, in the sensor frame (z points back towards the arm). It
    includes the hand's own weight, as the real sensor does before offset
    compensation: with the hand pointing straight up it reads about
    ``(0, 0, -10.3) N``; a held object adds its weight.

    Attributes:
        time_s: sim time [s].
        force_N: force, shape (3,) [N].
        torque_Nm: torque about the sensor origin, shape (3,) [N m].
    """

    time_s: float
    force_N: NDArray[np.float64]
    torque_Nm: NDArray[np.float64]


@dataclass(frozen=True, slots=True, kw_only=True)
class FingerContactForces:
    """Contact forces on each finger from anything that is not the robot.

    Attributes:
        time_s: sim time [s].
        left_N, right_N: magnitude of the net contact force on each finger [N].
        left_count, right_count: number of such contacts on each finger.
    """

    time_s: float
    left_N: float
    right_N: float
    left_count: int
    right_count: int


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class RGBDFrame:
    """One head RGB-D frame.

    Attributes:
        time_s: sim time of the capture [s].
        rgb: colour, ``uint8 (H, W, 3)``.
        depth_m: depth along the optical axis [m], ``float32 (H, W)``; 0 where the
            sensor has no return (outside its range).
        K: pinhole intrinsics (3, 3): ``[[fx, 0, cx], [0, fy, cy], [0, 0, 1]]`` in
            pixels, with pixel (u, v) = (column, row) centres at integers.
        T_world_camera: pose of the optical frame (z forward, x right, y down) in
            the world, (4, 4).
    """

    time_s: float
    rgb: NDArray[np.uint8]
    depth_m: NDArray[np.float32]
    K: NDArray[np.float64]
    T_world_camera: NDArray[np.float64]
