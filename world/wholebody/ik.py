r"""Weighted damped least squares (WDLS) differential IK and the whole-body split.

Notation (paper numbering, Mitrevski et al.):

* :math:`J \in \mathbb{R}^{m \times n}`: task Jacobian (``m`` task rows, ``n`` joints).
* :math:`W_x = \mathrm{diag}(w_x)`: task weights; :math:`W_q = \mathrm{diag}(w_q)`:
  joint weights (a large weight makes a joint move less).
* :math:`\dot x`: desired task velocity; :math:`\dot q`: joint velocity.

The WDLS solution (Nakamura & Hanafusa 1986; Wampler 1986; Chan & Lawrence 1988) is

.. math::
    \dot q = W_q^{-1} \tilde J^T (\tilde J W_q^{-1} \tilde J^T + \lambda^2 I)^{-1}
        W_x^{1/2} \dot x, \qquad \tilde J = W_x^{1/2} J,

computed here through the SVD of :math:`\tilde J W_q^{-1/2}` so that the damping
can grow smoothly near singularity (Maciejewski & Klein 1988):
:math:`\lambda^2 = \lambda_{\max}^2 (1 - (\sigma_{\min}/\epsilon)^2)` for
:math:`\sigma_{\min} < \epsilon`, else 0.

Whole-body split, eqs. (3)-(5): :math:`m_{cap} = \mathrm{clip}((\sigma_{\min} -
\sigma_l) / (\sigma_h - \sigma_l), 0, 1)`, the arm takes :math:`m_{cap} v` and the
base :math:`(1 - m_{cap}) v`. The clip at 0 is the fix of the original code, which
forgot the lower bound (a negative capability drove the base beyond ``v``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = (
    "DampingParams",
    "WDLSSolution",
    "WDLSSolver",
    "capability",
    "limit_joint_velocities",
    "smallest_singular_value",
    "split_velocity",
    "wdls",
)

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True, kw_only=True)
class DampingParams:
    r"""Singularity-robust damping.

    Attributes:
        lambda_max: largest damping factor, applied at :math:`\sigma_{\min} = 0`.
        epsilon: singular value below which damping starts.
    """

    lambda_max: float = 0.05
    epsilon: float = 0.05

    def __post_init__(self) -> None:
        """Validate ranges."""
        if self.lambda_max < 0.0 or self.epsilon <= 0.0:
            raise ValueError(
                f"need lambda_max >= 0 and epsilon > 0, got {self.lambda_max}, "
                f"{self.epsilon}"
            )


@dataclass(frozen=True, slots=True, kw_only=True)
class WDLSSolution:
    r"""The result of one WDLS step.

    Attributes:
        qd: joint velocities ``(n,)``.
        sigma_min: smallest singular value of the weighted Jacobian.
        damping: the damping factor :math:`\lambda` that was used.
    """

    qd: FloatArray
    sigma_min: float
    damping: float


class WDLSSolver:
    """WDLS with fixed weights and damping, validated once (the controller's hot path).

    Args:
        n_task: task rows ``m``.
        n_joints: joints ``n``.
        task_weights: per-row weights ``(m,)``, positive (default ones).
        joint_weights: per-joint weights ``(n,)``, positive; larger moves less
            (default ones).
        damping: damping schedule (default :class:`DampingParams`).

    Raises:
        ValueError: a weight has the wrong shape or is not positive.
    """

    def __init__(
        self,
        n_task: int,
        n_joints: int,
        *,
        task_weights: FloatArray | None = None,
        joint_weights: FloatArray | None = None,
        damping: DampingParams | None = None,
    ) -> None:
        wx = (
            np.ones(n_task) if task_weights is None else np.asarray(task_weights, float)
        )
        wq = (
            np.ones(n_joints)
            if joint_weights is None
            else np.asarray(joint_weights, float)
        )
        if wx.shape != (n_task,) or wq.shape != (n_joints,):
            raise ValueError(f"weights must have shapes ({n_task},) and ({n_joints},)")
        if np.any(wx <= 0.0) or np.any(wq <= 0.0):
            raise ValueError("weights must be positive")
        self._shape = (n_task, n_joints)
        self._sx = np.sqrt(wx)
        self._sq_inv = 1.0 / np.sqrt(wq)
        self._scale = self._sx[:, None] * self._sq_inv[None, :]
        params = damping or DampingParams()
        self._lambda_max2 = params.lambda_max**2
        self._epsilon = params.epsilon

    @property
    def kernel_arguments(
        self,
    ) -> tuple[FloatArray, FloatArray, FloatArray, float, float]:
        """The solver as the compiled follow step takes it.

        Returns:
            ``(scale, sqrt(w_x), 1 / sqrt(w_q), lambda_max**2, epsilon)``.
        """
        return (self._scale, self._sx, self._sq_inv, self._lambda_max2, self._epsilon)

    def solve(self, jacobian: FloatArray, task_velocity: FloatArray) -> WDLSSolution:
        """Solve one step.

        Args:
            jacobian: task Jacobian ``(m, n)``.
            task_velocity: desired task velocity ``(m,)``.

        Returns:
            Joint velocities, the weighted Jacobian's smallest singular value and
            the damping used.

        Raises:
            ValueError: shapes do not match the solver's.
        """
        if jacobian.shape != self._shape or task_velocity.shape != self._shape[:1]:
            raise ValueError(
                f"expected a {self._shape} Jacobian and a ({self._shape[0]},) task "
                f"velocity, got {jacobian.shape} and {task_velocity.shape}"
            )
        u, s, vt = np.linalg.svd(jacobian * self._scale, full_matrices=False)
        # min(m, n) singular values, descending: the last is the smallest.
        sigma_min = float(s[-1])
        lam2 = 0.0
        if sigma_min < self._epsilon:
            lam2 = self._lambda_max2 * (1.0 - (sigma_min / self._epsilon) ** 2)
        if lam2 > 0.0:
            gains = s / (s * s + lam2)
        elif sigma_min > 1e-12:
            gains = 1.0 / s  # every value is above the cut-off below
        else:
            gains = np.divide(1.0, s, out=np.zeros_like(s), where=s > 1e-12)
        qd_w = vt.T @ (gains * (u.T @ (self._sx * task_velocity)))
        return WDLSSolution(
            qd=self._sq_inv * qd_w, sigma_min=sigma_min, damping=lam2**0.5
        )


def wdls(
    jacobian: FloatArray,
    task_velocity: FloatArray,
    *,
    task_weights: FloatArray | None = None,
    joint_weights: FloatArray | None = None,
    damping: DampingParams | None = None,
) -> WDLSSolution:
    """Solve one weighted damped least-squares step (see :class:`WDLSSolver`).

    Args:
        jacobian: task Jacobian ``(m, n)``.
        task_velocity: desired task velocity ``(m,)``.
        task_weights: per-row weights ``(m,)``, positive (default ones).
        joint_weights: per-joint weights ``(n,)``, positive; larger moves less
            (default ones).
        damping: damping schedule (default :class:`DampingParams`).

    Returns:
        Joint velocities, the weighted Jacobian's smallest singular value and the
        damping used.

    Raises:
        ValueError: shapes do not match or a weight is not positive.
    """
    jac = np.asarray(jacobian, dtype=np.float64)
    xd = np.asarray(task_velocity, dtype=np.float64)
    m, n = jac.shape
    if xd.shape != (m,):
        raise ValueError(f"task_velocity has shape {xd.shape}, expected ({m},)")
    solver = WDLSSolver(
        m, n, task_weights=task_weights, joint_weights=joint_weights, damping=damping
    )
    return solver.solve(jac, xd)


def limit_joint_velocities(
    qd: FloatArray,
    q: FloatArray,
    *,
    lower: FloatArray,
    upper: FloatArray,
    velocity_limit: FloatArray,
    dt_s: float,
    margin: float = 0.0,
) -> FloatArray:
    """Keep joint velocities within their limits and positions within their range.

    The whole vector is scaled uniformly so the motion keeps its direction; then
    each joint's velocity is clipped so one period cannot cross its position
    limit (less ``margin``).

    Args:
        qd: proposed joint velocities ``(n,)`` [rad/s or m/s].
        q: current positions ``(n,)``.
        lower: lower position limits ``(n,)``.
        upper: upper position limits ``(n,)``.
        velocity_limit: absolute velocity limits ``(n,)``, positive.
        dt_s: control period [s].
        margin: distance kept from each position limit.

    Returns:
        The limited velocities ``(n,)``.
    """
    # Plain floats: the same IEEE operations as the array expression
    # np.clip(qd / ratio, min((lower + margin - q) / dt, 0), max((upper - margin -
    # q) / dt, 0)), without numpy's overhead per call on five joints.
    v = np.asarray(qd, dtype=np.float64).tolist()
    ratio = max(
        [
            abs(a) / b
            for a, b in zip(v, np.asarray(velocity_limit).tolist(), strict=True)
        ],
        default=0.0,
    )
    if ratio > 1.0:
        v = [a / ratio for a in v]
    out = []
    for a, qi, low, high in zip(
        v,
        np.asarray(q).tolist(),
        np.asarray(lower).tolist(),
        np.asarray(upper).tolist(),
        strict=True,
    ):
        top = (high - margin - qi) / dt_s
        bottom = (low + margin - qi) / dt_s
        top = top if top > 0.0 else 0.0
        bottom = bottom if bottom < 0.0 else 0.0
        out.append(bottom if a < bottom else top if a > top else a)
    return np.array(out)


def smallest_singular_value(jacobian: FloatArray) -> float:
    r"""The smallest singular value of a matrix (LAPACK's SVD, values only).

    A closed form through the 3x3 :math:`J J^T` was measured for the 3x5 position
    Jacobian: 6.2 against 9.5 us per call, but off by up to 3e-7 near rank
    deficiency (the cubic's cancellation) and not bitwise LAPACK's; the SVD stays.

    Args:
        jacobian: ``(m, n)``.

    Returns:
        :math:`\sigma_{\min} \ge 0` (of the ``min(m, n)`` values).
    """
    return float(np.linalg.svd(jacobian, compute_uv=False)[-1])


def capability(sigma_min: float, sigma_low: float, sigma_high: float) -> float:
    r"""The arm's capability coefficient :math:`m_{cap}`, eq. (3), clamped to [0, 1].

    Args:
        sigma_min: smallest singular value of the arm Jacobian.
        sigma_low: :math:`\sigma_l`, below which the arm stops and the base moves.
        sigma_high: :math:`\sigma_h`, above which the base stays still.

    Returns:
        :math:`m_{cap} \in [0, 1]`.

    Raises:
        ValueError: ``sigma_high <= sigma_low``.
    """
    if sigma_high <= sigma_low:
        raise ValueError(f"need sigma_high > sigma_low, got {sigma_high}, {sigma_low}")
    value = (sigma_min - sigma_low) / (sigma_high - sigma_low)
    return float(min(1.0, max(0.0, value)))


def split_velocity(velocity: FloatArray, m_cap: float) -> tuple[FloatArray, FloatArray]:
    """Share a desired end-effector velocity between arm and base, eqs. (4)-(5).

    Only the horizontal (x, y) components are shared; z always stays with the arm
    (the base cannot move vertically), as in the original implementation.

    Args:
        velocity: desired linear end-effector velocity in the world frame ``(3,)``.
        m_cap: capability coefficient in [0, 1].

    Returns:
        ``(v_arm, v_base)``: the arm's share ``(3,)`` and the base's share ``(3,)``
        (its z is 0); they sum to ``velocity``.
    """
    v = np.asarray(velocity, dtype=np.float64)
    v_base = np.zeros(3)
    v_base[:2] = (1.0 - m_cap) * v[:2]
    return v - v_base, v_base
