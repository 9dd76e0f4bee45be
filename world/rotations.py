"""Small rotation helpers for the controllers (hot path: no scipy objects)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ("rotation_error", "rotation_z", "wrap_angle")

FloatArray = NDArray[np.float64]


def rotation_error(R_desired: FloatArray, R_current: FloatArray) -> FloatArray:
    r"""Axis-angle vector that rotates ``R_current`` onto ``R_desired``.

    .. math:: e = \log(R_d R^T)^\vee \in \mathbb{R}^3

    expressed in the world frame (both rotations are frame-to-world).

    Args:
        R_desired: desired orientation (3, 3).
        R_current: current orientation (3, 3).

    Returns:
        The error (3,) [rad]: its direction is the axis, its norm the angle.
    """
    R = R_desired @ R_current.T
    # The trace as np.trace sums it (in order), without its call overhead.
    (r00, _, _), (_, r11, _), (_, _, r22) = R.tolist()
    cos = max(-1.0, min(1.0, 0.5 * (r00 + r11 + r22 - 1.0)))
    angle = math.acos(cos)
    axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    sin = math.sin(angle)
    if sin > 1e-6:
        return axis * (0.5 * angle / sin)
    if cos > 0.0:
        return 0.5 * axis  # small angle: log ~ (R - R^T) / 2
    # Near pi: the axis is the column of R + I with the largest norm.
    M = R + np.eye(3)
    column = M[:, int(np.argmax(np.linalg.norm(M, axis=0)))]
    return angle * column / np.linalg.norm(column)


def rotation_z(yaw_rad: float) -> FloatArray:
    """Rotation about z by ``yaw_rad``, (3, 3)."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def wrap_angle(angle_rad: float) -> float:
    """Wrap an angle to [-pi, pi)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi
