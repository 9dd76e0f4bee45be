r"""Exact discretisation of the transformation system, and its loop-free rollout.

Per dimension the transformation system is linear and time-invariant,

.. math::

    \frac{d}{dt} \begin{pmatrix} y \ \dot y \end{pmatrix}
    = \underbrace{\begin{pmatrix} 0 & 1 \ -K/\tau^2 & -D/\tau \end{pmatrix}}_{A}
      \begin{pmatrix} y \ \dot y \end{pmatrix}
    + \underbrace{\begin{pmatrix} 0 \ 1/\tau^2 \end{pmatrix}}_{B} w(t),

driven by :math:`w = K g + u(x(t)) + \tau^2 c`, a known function of time. Over one
step of length :math:`h` the input is represented by the cubic Hermite polynomial
through :math:`w` and :math:`\dot w` at both ends (both are evaluated exactly), and
the state is propagated by the matrix exponential:

.. math::

    z_{k+1} = e^{A h} z_k + \sum_{m=0}^{3} \int_0^h e^{A (h - \sigma)} B \,
    p_m(\sigma / h) \, d\sigma

with :math:`p_m` the Hermite basis. The integrals come from one 6x6 matrix
exponential (Van Loan 1978). The scheme is exact for inputs that are cubic over a
step, so its error is of fourth order in :math:`h` and independent of the stiffness
(no stability limit on :math:`h`). Because :math:`A` is the same for every dimension
and every step, the whole rollout is a second-order linear recurrence, run in C by
:func:`scipy.signal.lfilter` without a Python loop per step.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ("Discretisation", "discretise", "integrate")

# Hermite basis on [0, 1] as monomial coefficients (rows: w0, h*wd0, w1, h*wd1;
# columns: theta**0 .. theta**3).
_HERMITE = np.array(
    [
        [1.0, 0.0, -3.0, 2.0],
        [0.0, 1.0, -2.0, 1.0],
        [0.0, 0.0, 3.0, -2.0],
        [0.0, 0.0, -1.0, 1.0],
    ]
)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Discretisation:
    r"""One step of the transformation system, exact for cubic inputs.

    Attributes:
        dt_s: the step in [s].
        transition: :math:`e^{A h}`, shape ``(2, 2)``.
        gains: shape ``(4, 2)``: the state increments per unit of :math:`w_k`,
            :math:`h \dot w_k`, :math:`w_{k+1}` and :math:`h \dot w_{k+1}`.
    """

    dt_s: float
    transition: NDArray[np.float64]
    gains: NDArray[np.float64]


@functools.lru_cache(maxsize=256)
def discretise(
    stiffness: float, damping: float, duration_s: float, dt_s: float
) -> Discretisation:
    r"""Discretise :math:`\tau^2 \ddot y + D \tau \dot y + K y = w` exactly.

    Cached: a controller stepping at a fixed rate computes it once per motion.

    Args:
        stiffness: :math:`K = \alpha_y \beta_y`.
        damping: :math:`D = \alpha_y`.
        duration_s: :math:`\tau` in [s].
        dt_s: the step :math:`h` in [s], > 0.

    Returns:
        The discretisation.
    """
    tau = duration_s
    augmented = np.zeros((6, 6))
    augmented[0, 1] = 1.0
    augmented[1, 0] = -stiffness / tau**2
    augmented[1, 1] = -damping / tau
    augmented[1, 2] = 1.0 / tau**2
    # A chain of integrators p3' = p2, p2' = p1, p1' = p0 makes column 2 + m of the
    # exponential hold the integral of e^{A (h - s)} B s^m / m!.
    augmented[2, 3] = augmented[3, 4] = augmented[4, 5] = 1.0
    from scipy.linalg import expm  # scipy costs ~0.5 s to import: only when used

    exponential = expm(augmented * dt_s)
    moments = np.stack(
        [math.factorial(m) / dt_s**m * exponential[:2, 2 + m] for m in range(4)]
    )
    transition = exponential[:2, :2].copy()
    gains = _HERMITE @ moments
    transition.setflags(write=False)
    gains.setflags(write=False)
    return Discretisation(dt_s=dt_s, transition=transition, gains=gains)


def integrate(
    disc: Discretisation,
    y0: NDArray[np.float64],
    yd0: NDArray[np.float64],
    w: NDArray[np.float64],
    wd: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Run the recurrence over a whole input sequence, without a Python loop.

    Args:
        disc: the discretisation for the sample spacing of ``w``.
        y0: initial positions, shape ``(n_dims,)``.
        yd0: initial velocities, shape ``(n_dims,)``.
        w: the input at every sample, shape ``(n, n_dims)``.
        wd: its time derivative, shape ``(n, n_dims)``.

    Returns:
        ``(y, yd)`` at every sample, each of shape ``(n, n_dims)``.
    """
    from scipy.signal import lfilter  # ~0.5 s to import: only when rolling out

    h = disc.dt_s
    g = disc.gains
    # Increment of the state over step k -> k+1: (n - 1, 2, n_dims).
    increment = (
        g[0][None, :, None] * w[:-1, None, :]
        + g[1][None, :, None] * (h * wd[:-1, None, :])
        + g[2][None, :, None] * w[1:, None, :]
        + g[3][None, :, None] * (h * wd[1:, None, :])
    )
    # z[k] = sum_{j <= k} T^(k - j) s[j] with s[0] = z[0]: a 2x2 recurrence whose
    # components are IIR filters over the char. polynomial of T (Cayley-Hamilton).
    t = disc.transition
    denominator = np.array(
        [1.0, -(t[0, 0] + t[1, 1]), t[0, 0] * t[1, 1] - t[0, 1] * t[1, 0]]
    )
    s1 = np.concatenate([y0[None, :], increment[:, 0, :]], axis=0)
    s2 = np.concatenate([yd0[None, :], increment[:, 1, :]], axis=0)
    y = lfilter([1.0, -t[1, 1]], denominator, s1, axis=0) + lfilter(
        [0.0, t[0, 1]], denominator, s2, axis=0
    )
    yd = lfilter([0.0, t[1, 0]], denominator, s1, axis=0) + lfilter(
        [1.0, -t[0, 0]], denominator, s2, axis=0
    )
    return np.asarray(y, dtype=np.float64), np.asarray(yd, dtype=np.float64)
