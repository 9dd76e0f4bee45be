r"""A DMP step's arithmetic, compiled with numba (private to ``primitives.stepper``).

One call per control period does what :meth:`primitives.stepper.DMPStepper.step`
describes: the phase's decay, slowed by the robot's lag (phase stopping); the
forcing term's shape at the new phase (the normalised Gaussian sums of
:mod:`primitives.basis`, rescaled when they underflow); the exact discretisation's
transition of :mod:`primitives._hold` with the input held over the step; and the
read-out with the end correction of :mod:`primitives.end_blend`.

Why compiled: the state is three numbers per dimension and a few dozen basis
functions, and in numpy each of the step's twenty small-array operations cost
more in call overhead than its arithmetic (about 45 us of a 200 us server update,
docs/speed.md). The formulas are the numpy ones; the sums run in another order
(loops, not BLAS) and ``exp`` is the C library's, so the plan agrees with the
numpy expressions to rounding, not bitwise (``tests/primitives/test_stepper.py``
compares the stepper with the vectorised rollout, and the step with the numpy
formulas).

The first call in a process compiles the kernels or loads them from numba's cache
(``cache=True``: ``__pycache__`` beside this file).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from primitives import _step_layout as L
from primitives.end_blend import END_SHARE

__all__ = ("advance", "advance_to", "point", "read_out", "refresh", "step")

#: Below this normaliser the Gaussians are rescaled before they are summed.
UNDERFLOW = 1e-200


@njit(cache=True)
def _sums(  # noqa: PLR0917 - numba takes positional arguments
    x: float,
    centres: np.ndarray,
    widths: np.ndarray,
    weights_aug: np.ndarray,
    exponent: np.ndarray,
    shift: float,
    sums: np.ndarray,
) -> None:
    """``sums = [psi; dpsi/dx] @ [W^T | 1]`` at ``x``, psi scaled by ``e^-shift``."""
    nb = centres.shape[0]
    cols = weights_aug.shape[1]
    sums[:, :] = 0.0
    for i in range(nb):
        offset = x - centres[i]
        exponent[i] = offset * offset * -widths[i]
        psi = math.exp(exponent[i] - shift)
        dpsi = offset * psi * (-2.0 * widths[i])
        for j in range(cols):
            sums[0, j] += psi * weights_aug[i, j]
            sums[1, j] += dpsi * weights_aug[i, j]


@njit(cache=True)
def refresh(  # noqa: PLR0917 - numba takes positional arguments
    x: float,
    s: np.ndarray,
    ds: np.ndarray,
    start: np.ndarray,
    goal: np.ndarray,
    stiffness: float,
    hoffmann: bool,
    a: np.ndarray,
    b: np.ndarray,
) -> None:
    """The input ``a`` and ``b = da/dx`` from the shape ``s``, ``ds`` at ``x``."""
    for j in range(s.shape[0]):
        span = goal[j] - start[j]
        if hoffmann:
            a[j] = stiffness * (s[j] - span * x)
            b[j] = stiffness * (ds[j] - span)
        else:
            a[j] = s[j] * span
            b[j] = ds[j] * span


@njit(cache=True)
def point(  # noqa: PLR0917
    x: float,
    centres: np.ndarray,
    widths: np.ndarray,
    weights_aug: np.ndarray,
    exponent: np.ndarray,
    sums: np.ndarray,
    start: np.ndarray,
    goal: np.ndarray,
    stiffness: float,
    hoffmann: bool,
    s: np.ndarray,
    ds: np.ndarray,
    a: np.ndarray,
    b: np.ndarray,
) -> None:
    """The shape ``s = x f(x)``, its derivative ``ds`` and the input parts at ``x``."""
    _sums(x, centres, widths, weights_aug, exponent, 0.0, sums)
    last = weights_aug.shape[1] - 1
    if not sums[0, last] > UNDERFLOW:
        # Far past the last centre every Gaussian underflows: rescale them all by
        # the largest (the normalised sums do not change).
        _sums(x, centres, widths, weights_aug, exponent, np.max(exponent), sums)
    inverse = 1.0 / sums[0, last]
    for j in range(last):
        mean = sums[0, j] * inverse
        dmean = (sums[1, j] - mean * sums[1, last]) * inverse
        s[j] = x * mean
        ds[j] = mean + x * dmean
    refresh(x, s, ds, start, goal, stiffness, hoffmann, a, b)


@njit(cache=True)
def read_out(  # noqa: PLR0917
    x: float,
    rate: float,
    tau: float,
    alpha_x: float,
    end_phase: float,
    rows: np.ndarray,
    corrected: bool,
    goal: np.ndarray,
    shortfall: np.ndarray,
    velocity_shortfall: np.ndarray,
    out_y: np.ndarray,
    out_yd: np.ndarray,
) -> None:
    """The plan as read out: the state, with the end correction when ``corrected``."""
    n = out_y.shape[0]
    if not corrected:
        for j in range(n):
            out_y[j] = rows[0, j]
            out_yd[j] = rows[1, j]
        return
    u = -math.log(x) / alpha_x
    if x <= end_phase:
        u = max(1.0, u)
    if u >= 1.0:
        for j in range(n):
            out_y[j] = goal[j]
            out_yd[j] = 0.0
        return
    u_rate = rate / tau
    w = END_SHARE
    v = min(max((u - (1.0 - w)) / w, 0.0), 1.0)
    v2, v3 = v * v, v * v * v
    hp = v3 * (10.0 + v * (-15.0 + 6.0 * v))
    hv = w * v3 * (-4.0 + v * (7.0 - 3.0 * v))
    dhp = 30.0 * v2 * (1.0 - v) ** 2 / w
    dhv = v2 * (-12.0 + v * (28.0 - 15.0 * v))
    for j in range(n):
        out_y[j] = rows[0, j] + hp * shortfall[j] + (hv * tau) * velocity_shortfall[j]
        out_yd[j] = (
            rows[1, j]
            + (dhp * u_rate) * shortfall[j]
            + (dhv * u_rate * tau) * velocity_shortfall[j]
        )


@njit(cache=True)
def advance(  # noqa: PLR0917
    x0: float,
    dt: float,
    tau: float,
    alpha_x: float,
    gain: float,
    executed: np.ndarray,
    rows: np.ndarray,
    matrix: np.ndarray,
    constant: np.ndarray,
    extra: np.ndarray,
    centres: np.ndarray,
    widths: np.ndarray,
    weights_aug: np.ndarray,
    exponent: np.ndarray,
    sums: np.ndarray,
    start: np.ndarray,
    goal: np.ndarray,
    stiffness: float,
    hoffmann: bool,
    s: np.ndarray,
    ds: np.ndarray,
    a: np.ndarray,
    b: np.ndarray,
    end_phase: float,
    corrected: bool,
    fix_goal: np.ndarray,
    shortfall: np.ndarray,
    velocity_shortfall: np.ndarray,
    out_y: np.ndarray,
    out_yd: np.ndarray,
) -> tuple[float, float]:
    """One step from phase ``x0`` by ``dt`` [s]; updates the state and the read-out.

    ``rows`` holds y, yd, a(x0), h da/dt(x0), a(x1), h da/dt(x1); the input is
    ``w = K g + a`` with ``K g`` (and a held coupling, ``extra``) in the constant
    part. ``gain > 0`` slows the phase by the lag of ``executed`` behind the last
    read-out ``out_y``.

    Returns:
        ``(x1, rate)``: the new phase and the phase's rate factor of the step.
    """
    n = rows.shape[1]
    rate = 1.0
    if gain > 0.0:
        lag2 = 0.0
        for j in range(n):
            lag = executed[j] - out_y[j]
            lag2 += lag * lag
        rate = 1.0 / (1.0 + gain * lag2)
    decay = -alpha_x * rate / tau
    x1 = x0 * math.exp(decay * dt)
    h0 = decay * x0 * dt
    for j in range(n):
        rows[3, j] = b[j] * h0
    point(
        x1, centres, widths, weights_aug, exponent, sums, start, goal, stiffness,
        hoffmann, s, ds, a, b,
    )  # fmt: skip
    h1 = decay * x1 * dt
    for j in range(n):
        rows[4, j] = a[j]
        rows[5, j] = b[j] * h1
    for j in range(n):
        y = 0.0
        yd = 0.0
        for r in range(6):
            y += matrix[0, r] * rows[r, j]
            yd += matrix[1, r] * rows[r, j]
        rows[0, j] = y + constant[0, j] + extra[0, j]
        rows[1, j] = yd + constant[1, j] + extra[1, j]
        rows[2, j] = rows[4, j]
    read_out(
        x1, rate, tau, alpha_x, end_phase, rows, corrected, fix_goal, shortfall,
        velocity_shortfall, out_y, out_yd,
    )  # fmt: skip
    return x1, rate


@njit(cache=True)
def advance_to(  # noqa: PLR0917
    x: float,
    dt: float,
    remaining: float,
    tau: float,
    alpha_x: float,
    rows: np.ndarray,
    matrix: np.ndarray,
    constant: np.ndarray,
    extra: np.ndarray,
    centres: np.ndarray,
    widths: np.ndarray,
    weights_aug: np.ndarray,
    exponent: np.ndarray,
    sums: np.ndarray,
    start: np.ndarray,
    goal: np.ndarray,
    stiffness: float,
    hoffmann: bool,
    s: np.ndarray,
    ds: np.ndarray,
    a: np.ndarray,
    b: np.ndarray,
    end_phase: float,
    out_y: np.ndarray,
    out_yd: np.ndarray,
) -> tuple[float, float]:
    """:func:`advance` by ``dt`` while at least ``dt`` of ``remaining`` is left.

    No phase stopping and no end correction (the prediction of the end); the
    same calls the stepper's Python loop makes, one per step.

    Returns:
        ``(x, remaining)`` after the full steps.
    """
    while remaining > 1e-12 and remaining >= dt:
        x, _ = advance(
            x, dt, tau, alpha_x, 0.0, out_y, rows, matrix, constant, extra,
            centres, widths, weights_aug, exponent, sums, start, goal, stiffness,
            hoffmann, s, ds, a, b, end_phase, False, goal, goal, goal, out_y,
            out_yd,
        )  # fmt: skip
        remaining -= dt
    return x, remaining


@njit(cache=True)
def step(  # noqa: PLR0917 - numba takes positional arguments
    x0: float,
    dt: float,
    tau: float,
    alpha_x: float,
    gain: float,
    stiffness: float,
    hoffmann: bool,
    end_phase: float,
    corrected: bool,
    coupled: bool,
    vec: np.ndarray,
    basis: np.ndarray,
    weights_aug: np.ndarray,
    sums: np.ndarray,
    matrix: np.ndarray,
) -> tuple[float, float]:
    """:func:`advance` on the stepper's packed state (:mod:`primitives._step_layout`).

    The rows of ``vec`` and ``basis`` are the arrays :func:`advance` takes, in
    one argument each: the same arithmetic on the same numbers.
    """
    extra = vec[L.EXTRA : L.EXTRA + 2] if coupled else vec[L.NO_EXTRA : L.NO_EXTRA + 2]
    return advance(
        x0, dt, tau, alpha_x, gain, vec[L.EXECUTED], vec[L.ROWS : L.ROWS + 6], matrix,
        vec[L.CONSTANT : L.CONSTANT + 2], extra, basis[L.CENTRES], basis[L.WIDTHS],
        weights_aug, basis[L.EXPONENT], sums, vec[L.START], vec[L.GOAL], stiffness,
        hoffmann, vec[L.SHAPE], vec[L.SHAPE_RATE], vec[L.INPUT], vec[L.INPUT_RATE],
        end_phase, corrected, vec[L.FIX_GOAL], vec[L.SHORTFALL],
        vec[L.VELOCITY_SHORTFALL], vec[L.OUT_Y], vec[L.OUT_YD],
    )  # fmt: skip
