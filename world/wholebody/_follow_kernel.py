r"""The follow step's arithmetic, compiled with numba (private to ``world.wholebody``).

One call per control period does what :mod:`world.wholebody.follow` describes in
steps 2-4, with the same formulas as the reference functions in
:mod:`world.wholebody.ik` and :mod:`world.rotations` (the tests compare them):

* the plan in the world frame and the desired velocity
  :math:`v = \dot y_{plan} + K_p (y_{plan} - y)`, capped in speed; the orientation
  command :math:`\omega = K_o \log(R_d R^T)^\vee`, capped;
* :math:`\sigma_{\min}` of the arm's position Jacobian and :math:`m_{cap}`, eq. (3);
  the split, eqs. (4)-(5);
* the WDLS solve on the 6-D task (a one-sided Jacobi SVD: for a 6x5 matrix a few
  hundred flops, where LAPACK's allocates its workspace and reduces to bidiagonal
  form) and the joint speed and position limits;
* the base's share in the base frame.

Why compiled: the problem is a 6x5 Jacobian, and in numpy each of the step's
two dozen small-array operations costs more in call overhead than its arithmetic
(the profile in docs/speed.md: the tick's arithmetic took about half of a server
update). Compiled, the arithmetic is a few microseconds. The numbers agree with
the numpy reference to rounding, not bitwise (the small matrix products and the
singular values are summed in another order); docs/speed.md says what that did
to the campaigns.

The first call in a process compiles the kernel, or loads it from numba's cache
(``cache=True``: ``__pycache__`` beside this file).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from world.rotations import rotation_error, rotation_z
from world.wholebody.ik import (
    WDLSSolver,
    capability,
    limit_joint_velocities,
    smallest_singular_value,
    split_velocity,
)

__all__ = (
    "follow_arithmetic",
    "follow_arithmetic_reference",
    "follow_packed",
    "pack_constants",
)


@njit(cache=True)
def _rotation_error(R_desired: np.ndarray, R_current: np.ndarray) -> np.ndarray:
    """``world.rotations.rotation_error``."""
    R = R_desired @ R_current.T
    cos = 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)
    cos = max(-1.0, min(1.0, cos))
    angle = math.acos(cos)
    axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    sin = math.sin(angle)
    if sin > 1e-6:
        return axis * (0.5 * angle / sin)
    if cos > 0.0:
        return 0.5 * axis
    M = R + np.eye(3)
    best, norm_best = 0, -1.0
    for k in range(3):
        n = math.sqrt(M[0, k] ** 2 + M[1, k] ** 2 + M[2, k] ** 2)
        if n > norm_best:
            best, norm_best = k, n
    column: np.ndarray = angle * M[:, best] / norm_best
    return column


#: A pair of columns counts as orthogonal once their cosine is below this.
_JACOBI_TOLERANCE = 1e-15
#: At most this many sweeps (a 6x5 matrix converges in 4-7).
_JACOBI_SWEEPS = 40


@njit(cache=True)
def _jacobi_orthogonalise(A: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One-sided Jacobi SVD: ``A V = W`` with ``W``'s columns orthogonal.

    Plane rotations of column pairs (Hestenes' method) until every pair's cosine
    is below :data:`_JACOBI_TOLERANCE`. The singular values are the column
    norms of ``W``, in no particular order (``A = U S V^T`` with ``U`` the
    normalised columns). For a matrix this small a few hundred flops, where
    LAPACK's SVD through numba allocates its workspace and runs a bidiagonal
    reduction: most of the step's time before (docs/speed.md).

    Args:
        A: an (m, n) matrix, m >= n.

    Returns:
        ``(W, V, squared)``: ``A V`` (m, n), the rotation ``V`` (n, n) and the
        squared column norms of ``W`` (the squared singular values) (n,).
    """
    m, n = A.shape
    W = A.copy()
    V = np.eye(n)
    for _ in range(_JACOBI_SWEEPS):
        rotated = False
        for p in range(n - 1):
            for q in range(p + 1, n):
                alpha = 0.0
                beta = 0.0
                gamma = 0.0
                for k in range(m):
                    alpha += W[k, p] * W[k, p]
                    beta += W[k, q] * W[k, q]
                    gamma += W[k, p] * W[k, q]
                if abs(gamma) <= _JACOBI_TOLERANCE * math.sqrt(alpha * beta):
                    continue
                rotated = True
                zeta = (beta - alpha) / (2.0 * gamma)
                t = 1.0 / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
                if zeta < 0.0:
                    t = -t
                c = 1.0 / math.sqrt(1.0 + t * t)
                s = c * t
                for k in range(m):
                    wp, wq = W[k, p], W[k, q]
                    W[k, p] = c * wp - s * wq
                    W[k, q] = s * wp + c * wq
                for k in range(n):
                    vp, vq = V[k, p], V[k, q]
                    V[k, p] = c * vp - s * vq
                    V[k, q] = s * vp + c * vq
        if not rotated:
            break
    squared = np.zeros(n)
    for j in range(n):
        for k in range(m):
            squared[j] += W[k, j] * W[k, j]
    return W, V, squared


@njit(cache=True)
def wdls_solve(  # noqa: PLR0917 - numba takes positional arguments
    jac: np.ndarray,
    task: np.ndarray,
    scale: np.ndarray,
    sx: np.ndarray,
    sq_inv: np.ndarray,
    lambda_max2: float,
    epsilon: float,
) -> np.ndarray:
    """``ik.WDLSSolver.solve``'s joint velocities, through the Jacobi SVD.

    With ``A = J * scale = U S V^T`` the damped solve is
    ``V diag(s / (s^2 + lambda^2)) U^T b``. For m >= n, Jacobi gives ``A V = W
    = U S``, so ``u_i . b / s_i = w_i . b / s_i^2``; for m < n (the reach search
    with the base) it runs on ``A^T``, whose rotation is ``U`` and whose
    orthogonal columns are ``V S``. Either way no normalised singular vector is
    needed, and the ``min(m, n)`` singular values are the ones the numpy SVD gives.
    """
    m, n = jac.shape
    b = sx * task
    if m >= n:
        W, V, s2 = _jacobi_orthogonalise(jac * scale)
    else:
        V, W, s2 = _jacobi_orthogonalise((jac * scale).T.copy())
    # W (m, k) pairs with b, V (n, k) gives the joints, k = min(m, n).
    k_count = s2.shape[0]
    smallest = math.sqrt(np.min(s2))
    lam2 = 0.0
    if smallest < epsilon:
        lam2 = lambda_max2 * (1.0 - (smallest / epsilon) ** 2)
    coefficients = np.zeros(k_count)
    for i in range(k_count):
        projection = 0.0
        for k in range(m):
            projection += W[k, i] * b[k]
        if lam2 > 0.0:
            coefficients[i] = projection / (s2[i] + lam2)
        elif math.sqrt(s2[i]) > 1e-12:
            coefficients[i] = projection / s2[i]
    return sq_inv * (V @ coefficients)


@njit(cache=True)
def follow_arithmetic(  # noqa: PLR0917 - numba takes positional arguments
    jac: np.ndarray,
    executed: np.ndarray,
    planned_frame: np.ndarray,
    velocity_frame: np.ndarray,
    T_world_frame: np.ndarray,
    R_desired: np.ndarray,
    R_current: np.ndarray,
    yaw: float,
    use_base: bool,
    q_arm: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    velocity_limit: np.ndarray,
    gains: np.ndarray,
    scale: np.ndarray,
    sx: np.ndarray,
    sq_inv: np.ndarray,
    lambda_max2: float,
    epsilon: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float, float]:
    """One period's commands from the kinematics and the motion's step.

    Args:
        jac: the grasp point's Jacobian over the arm (6, 5), world-aligned.
        executed: the grasp point now (3,) [m].
        planned_frame: the motion's planned position in its frame (3,) [m].
        velocity_frame: the motion's planned velocity in its frame (3,) [m/s].
        T_world_frame: the motion's frame (the base at the goal's start) (4, 4).
        R_desired: the held orientation (3, 3).
        R_current: the hand's orientation now (3, 3).
        yaw: the base's heading now [rad].
        use_base: let the base take its share.
        q_arm: the arm joints now (5,).
        lower: lower joint limits (5,).
        upper: upper joint limits (5,).
        velocity_limit: joint speed limits (5,).
        gains: position gain, speed cap, orientation gain, rotation speed cap,
            sigma_low, sigma_high, control period, joint-limit margin (8,).
        scale: the WDLS's weight scaling ``sqrt(w_x) / sqrt(w_q)`` (6, 5).
        sx: ``sqrt(w_x)`` (6,).
        sq_inv: ``1 / sqrt(w_q)`` (5,).
        lambda_max2: the largest damping, squared.
        epsilon: the singular value where damping starts.

    Returns:
        ``(qd, wdls_qd, planned, v_base_frame, sigma_min, m_cap)``: the limited
        joint velocities (5,), the WDLS solution before the limits (5,), the plan
        in the world (3,), the base's velocity command in its own frame
        (vx, vy) (2,), sigma_min of the position Jacobian and m_cap.
    """
    position_gain, max_speed, orientation_gain, max_rotation = (
        gains[0],
        gains[1],
        gains[2],
        gains[3],
    )
    sigma_low, sigma_high, dt, margin = gains[4], gains[5], gains[6], gains[7]
    R_wf = np.ascontiguousarray(T_world_frame[:3, :3])
    t_wf = T_world_frame[:3, 3]
    planned = R_wf @ planned_frame + t_wf
    velocity = R_wf @ velocity_frame + position_gain * (planned - executed)
    speed = math.sqrt(velocity[0] ** 2 + velocity[1] ** 2 + velocity[2] ** 2)
    if speed > max_speed:
        velocity = velocity * (max_speed / speed)
    omega = orientation_gain * _rotation_error(
        np.ascontiguousarray(R_desired), np.ascontiguousarray(R_current)
    )
    omega_norm = math.sqrt(omega[0] ** 2 + omega[1] ** 2 + omega[2] ** 2)
    if omega_norm > max_rotation:
        omega = omega * (max_rotation / omega_norm)
    # sigma_min of the position rows, eq. (3), and the split, eqs. (4)-(5).
    # The position rows' singular values are those of their transpose (5, 3).
    sigma_min = math.sqrt(np.min(_jacobi_orthogonalise(jac[:3].T.copy())[2]))
    m_cap = 1.0
    if use_base:
        m_cap = min(1.0, max(0.0, (sigma_min - sigma_low) / (sigma_high - sigma_low)))
    v_base = np.zeros(3)
    v_base[0] = (1.0 - m_cap) * velocity[0]
    v_base[1] = (1.0 - m_cap) * velocity[1]
    task = np.empty(6)
    task[:3] = velocity - v_base
    task[3:] = omega
    wdls_qd = wdls_solve(jac, task, scale, sx, sq_inv, lambda_max2, epsilon)
    # Joint speed and position limits (ik.limit_joint_velocities).
    ratio = 0.0
    for i in range(wdls_qd.shape[0]):
        ratio = max(ratio, abs(wdls_qd[i]) / velocity_limit[i])
    qd = wdls_qd / ratio if ratio > 1.0 else wdls_qd.copy()
    for i in range(qd.shape[0]):
        top = max((upper[i] - margin - q_arm[i]) / dt, 0.0)
        bottom = min((lower[i] + margin - q_arm[i]) / dt, 0.0)
        qd[i] = min(max(qd[i], bottom), top)
    # The base never rotates: its share, a world velocity, in its own frame.
    c, s_yaw = math.cos(yaw), math.sin(yaw)
    v_base_frame = np.array(
        [c * v_base[0] + s_yaw * v_base[1], -s_yaw * v_base[0] + c * v_base[1]]
    )
    return qd, wdls_qd, planned, v_base_frame, sigma_min, m_cap


def pack_constants(  # noqa: PLR0917 - the kernel's constant arguments, in order
    lower: np.ndarray,
    upper: np.ndarray,
    velocity_limit: np.ndarray,
    gains: np.ndarray,
    scale: np.ndarray,
    sx: np.ndarray,
    sq_inv: np.ndarray,
) -> np.ndarray:
    """:func:`follow_arithmetic`'s arguments that stay fixed over a goal, in one array.

    :func:`follow_packed` reads them back as views: numba types every argument
    of every call (about 0.1 us an array), and these seven do not change.
    """
    return np.concatenate(
        [lower, upper, velocity_limit, gains, np.ravel(scale), sx, sq_inv]
    ).astype(np.float64)


@njit(cache=True)
def follow_packed(  # noqa: PLR0917 - numba takes positional arguments
    jac: np.ndarray,
    executed: np.ndarray,
    planned_frame: np.ndarray,
    velocity_frame: np.ndarray,
    T_world_frame: np.ndarray,
    R_desired: np.ndarray,
    R_current: np.ndarray,
    yaw: float,
    use_base: bool,
    q_arm: np.ndarray,
    constants: np.ndarray,
    lambda_max2: float,
    epsilon: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float, float]:
    """:func:`follow_arithmetic` with its fixed arrays from :func:`pack_constants`.

    The same arithmetic on the same numbers: the views hold the values the
    separate arrays held.
    """
    n = q_arm.shape[0]
    at = 3 * n + 8  # after the limits, the speeds and the gains
    return follow_arithmetic(
        jac, executed, planned_frame, velocity_frame, T_world_frame, R_desired,
        R_current, yaw, use_base, q_arm, constants[0:n], constants[n : 2 * n],
        constants[2 * n : 3 * n], constants[3 * n : at],
        constants[at : at + 6 * n].reshape((6, n)),
        constants[at + 6 * n : at + 6 * n + 6],
        constants[at + 6 * n + 6 : at + 7 * n + 6], lambda_max2, epsilon,
    )  # fmt: skip


def follow_arithmetic_reference(  # noqa: PLR0917 - the kernel's arguments
    jac: np.ndarray,
    executed: np.ndarray,
    planned_frame: np.ndarray,
    velocity_frame: np.ndarray,
    T_world_frame: np.ndarray,
    R_desired: np.ndarray,
    R_current: np.ndarray,
    yaw: float,
    use_base: bool,
    q_arm: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    velocity_limit: np.ndarray,
    gains: np.ndarray,
    solver: WDLSSolver,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float, float]:
    """:func:`follow_arithmetic` through the numpy functions, not compiled.

    The follow step as it was before it was compiled: what the tests compare the
    kernel with and the benchmark times beside it. The arguments are the kernel's,
    with the solver itself in place of its ``kernel_arguments``.
    """
    kp, max_speed, ko, max_rotation, sigma_low, sigma_high, dt, margin = gains
    R_wf, t_wf = T_world_frame[:3, :3], T_world_frame[:3, 3]
    planned = R_wf @ planned_frame + t_wf
    velocity = R_wf @ velocity_frame + kp * (planned - executed)
    speed = float(np.linalg.norm(velocity))
    if speed > max_speed:
        velocity = velocity * (max_speed / speed)
    omega = ko * rotation_error(R_desired, R_current)
    omega_norm = float(np.linalg.norm(omega))
    if omega_norm > max_rotation:
        omega = omega * (max_rotation / omega_norm)
    sigma_min = smallest_singular_value(jac[:3])
    m_cap = capability(sigma_min, sigma_low, sigma_high) if use_base else 1.0
    v_arm, v_base = split_velocity(velocity, m_cap)
    solution = solver.solve(jac, np.concatenate([v_arm, omega]))
    qd = limit_joint_velocities(
        solution.qd,
        q_arm,
        lower=lower,
        upper=upper,
        velocity_limit=velocity_limit,
        dt_s=float(dt),
        margin=float(margin),
    )
    v_base_frame = (rotation_z(yaw).T @ v_base)[:2]
    return qd, solution.qd, planned, v_base_frame, sigma_min, m_cap
