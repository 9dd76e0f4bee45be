"""A serial chain's forward kinematics and Jacobian, compiled (``world.robot.chain``).

The first call in a process compiles it or loads it from numba's cache
(``cache=True``: ``__pycache__`` beside this file).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ("pose_and_jacobian", "pose_and_jacobian_packed")


@njit(cache=True)
def pose_and_jacobian(  # noqa: PLR0917 - numba takes positional arguments
    values: np.ndarray,
    placements: np.ndarray,
    axes: np.ndarray,
    revolute: np.ndarray,
    source: np.ndarray,
    ratio: np.ndarray,
    column: np.ndarray,
    frame_placement: np.ndarray,
    n_columns: int,
) -> tuple[np.ndarray, np.ndarray]:
    """``T_world_frame`` (4, 4) and the world-aligned Jacobian (6, n_columns).

    Joint ``k`` sits at ``placements[k]`` in its parent, moves about (revolute) or
    along ``axes[k]`` by ``ratio[k] * values[source[k]]`` and adds its column,
    scaled by ``ratio[k]``, to column ``column[k]`` (none for -1).
    """
    n = placements.shape[0]
    R = np.eye(3)
    p = np.zeros(3)
    origins = np.empty((n, 3))
    world_axes = np.empty((n, 3))
    for k in range(n):
        M = placements[k]
        # Into the joint's frame: p += R M_t, R = R M_R.
        Rn = np.empty((3, 3))
        for i in range(3):
            p_i = p[i]
            for j in range(3):
                p_i += R[i, j] * M[j, 3]
            for m in range(3):
                acc = 0.0
                for j in range(3):
                    acc += R[i, j] * M[j, m]
                Rn[i, m] = acc
            p[i] = p_i
        R = Rn
        a0, a1, a2 = axes[k, 0], axes[k, 1], axes[k, 2]
        for i in range(3):
            origins[k, i] = p[i]
            world_axes[k, i] = R[i, 0] * a0 + R[i, 1] * a1 + R[i, 2] * a2
        q = ratio[k] * values[source[k]]
        if revolute[k]:
            # Rodrigues: cos I + sin [a]x + (1 - cos) a a^T.
            c, s = math.cos(q), math.sin(q)
            t = 1.0 - c
            J = np.empty((3, 3))
            J[0, 0] = c + t * a0 * a0
            J[0, 1] = t * a0 * a1 - s * a2
            J[0, 2] = t * a0 * a2 + s * a1
            J[1, 0] = t * a1 * a0 + s * a2
            J[1, 1] = c + t * a1 * a1
            J[1, 2] = t * a1 * a2 - s * a0
            J[2, 0] = t * a2 * a0 - s * a1
            J[2, 1] = t * a2 * a1 + s * a0
            J[2, 2] = c + t * a2 * a2
            Rn = np.empty((3, 3))
            for i in range(3):
                for cc in range(3):
                    Rn[i, cc] = (
                        R[i, 0] * J[0, cc] + R[i, 1] * J[1, cc] + R[i, 2] * J[2, cc]
                    )
            R = Rn
        else:
            for i in range(3):
                p[i] += world_axes[k, i] * q
    T = np.eye(4)
    for i in range(3):
        p_i = p[i]
        for j in range(3):
            p_i += R[i, j] * frame_placement[j, 3]
        T[i, 3] = p_i
        for m in range(3):
            T[i, m] = (
                R[i, 0] * frame_placement[0, m]
                + R[i, 1] * frame_placement[1, m]
                + R[i, 2] * frame_placement[2, m]
            )
    jac = np.zeros((6, n_columns))
    for k in range(n):
        col = column[k]
        if col < 0:
            continue
        w0, w1, w2 = world_axes[k, 0], world_axes[k, 1], world_axes[k, 2]
        r = ratio[k]
        if revolute[k]:
            d0 = T[0, 3] - origins[k, 0]
            d1 = T[1, 3] - origins[k, 1]
            d2 = T[2, 3] - origins[k, 2]
            jac[0, col] += r * (w1 * d2 - w2 * d1)
            jac[1, col] += r * (w2 * d0 - w0 * d2)
            jac[2, col] += r * (w0 * d1 - w1 * d0)
            jac[3, col] += r * w0
            jac[4, col] += r * w1
            jac[5, col] += r * w2
        else:
            jac[0, col] += r * w0
            jac[1, col] += r * w1
            jac[2, col] += r * w2
    return T, jac


@njit(cache=True)
def pose_and_jacobian_packed(
    values: np.ndarray, floats: np.ndarray, ints: np.ndarray, n_columns: int
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`pose_and_jacobian` with the chain packed (``SerialChain``'s layout).

    ``floats`` holds the placements (n, 4, 4), the axes (n, 3), the ratios (n,)
    and the frame's placement (4, 4); ``ints`` the revolute flags, the sources and
    the columns (n each). The same arithmetic on the same numbers, in two
    arguments where there were seven (numba types each argument of each call).
    """
    n = ints.shape[0] // 3
    a = 16 * n
    b = a + 3 * n
    return pose_and_jacobian(
        values, floats[0:a].reshape((n, 4, 4)), floats[a:b].reshape((n, 3)),
        ints[0:n], ints[n : 2 * n], floats[b : b + n], ints[2 * n : 3 * n],
        floats[b + n : b + n + 16].reshape((4, 4)), n_columns,
    )  # fmt: skip
