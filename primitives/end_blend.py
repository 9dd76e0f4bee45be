r"""Ending at the goal: the DMP's shortfall at its nominal end, spread over the motion.

At its nominal duration :math:`\tau` a DMP has not arrived: the phase is still
:math:`e^{-\alpha_x}` there (0.01 for :math:`\alpha_x = \ln 100`, 0.37 for the
paper's :math:`\alpha_x = 1`) and the spring is still settling, so a goal moved by
10 cm ends 2.5 mm short and still moving. A grasp approach needs its end point.
The output adds a correction that grows from nothing at the start to exactly the
shortfall at the end,

.. math::

    y_{out}(t) = y(t) + h_p(u)\, r + h_v(u)\, \tau\, \nu, \qquad
    r = g - y(\tau),\quad \nu = -\dot y(\tau),

applied over the last share :data:`END_SHARE` of the motion: with :math:`u = t /
\tau` (in phase time when the phase is stopped) and :math:`v = (u - 1 + w) / w`,
the quintic Hermite blends :math:`h_p = 10v^3 - 15v^4 + 6v^5` and :math:`h_v = w
(-4v^3 + 7v^4 - 3v^5)` (zero value, rate and curvature at :math:`v = 0`; at the end
:math:`h_p = 1`, :math:`h_v = 0`, :math:`dh_p/du = 0`, :math:`dh_v/du = 1`). So
the motion ends at the goal at rest and then stays there, position and velocity
continuous, and the correction is only as large as the shortfall: a DMP that
reproduces its demonstration is changed by its own small end error, not
re-shaped. The transformation system itself is not changed, only what is read
from it.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ("END_SHARE", "EndCorrection", "hermite_blends")

#: The share of the motion, at its end, over which the correction is applied: the
#: velocity part is a hump of height ~0.1 x END_SHARE x tau x the end velocity, so
#: a short share keeps it small; the position part is the shortfall itself.
END_SHARE: float = 0.2


def hermite_blends(
    u: NDArray[np.float64] | float, share: float = END_SHARE
) -> tuple[NDArray[np.float64], ...]:
    """``h_p, h_p', h_p'', h_v, h_v', h_v''`` at ``u``, derivatives in ``u``.

    Zero before ``1 - share``; past 1 the blends hold their end values with zero
    derivatives.
    """
    w = float(share)
    v = np.clip((np.asarray(u, dtype=np.float64) - (1.0 - w)) / w, 0.0, 1.0)
    v2, v3 = v * v, v * v * v
    hp = v3 * (10.0 + v * (-15.0 + 6.0 * v))
    dhp = 30.0 * v2 * (1.0 - v) ** 2 / w
    ddhp = 60.0 * v * (1.0 - v) * (1.0 - 2.0 * v) / (w * w)
    hv = w * v3 * (-4.0 + v * (7.0 - 3.0 * v))
    dhv = v2 * (-12.0 + v * (28.0 - 15.0 * v))
    ddhv = v * (-24.0 + v * (84.0 - 60.0 * v)) / w
    past = np.asarray(u, dtype=np.float64) >= 1.0
    dhp, ddhp, dhv, ddhv = (np.where(past, 0.0, d) for d in (dhp, ddhp, dhv, ddhv))
    return np.asarray(hp), dhp, ddhp, np.asarray(hv), dhv, ddhv


def _scalar_blends(u: float, w: float) -> tuple[float, ...]:
    """:func:`hermite_blends` at one ``u < 1``, in plain floats.

    The same IEEE operations in the same order as the array version (the tests
    compare them bitwise); a stepped motion reads one ``u`` per control period, and
    on 0-d arrays numpy's call overhead was most of a DMP step's cost. From ``u =
    1`` on, :meth:`EndCorrection._apply_one` gives the goal at rest without them.
    """
    v = min(max((u - (1.0 - w)) / w, 0.0), 1.0)
    v2, v3 = v * v, v * v * v
    hp = v3 * (10.0 + v * (-15.0 + 6.0 * v))
    hv = w * v3 * (-4.0 + v * (7.0 - 3.0 * v))
    dhp = 30.0 * v2 * (1.0 - v) ** 2 / w
    ddhp = 60.0 * v * (1.0 - v) * (1.0 - 2.0 * v) / (w * w)
    dhv = v2 * (-12.0 + v * (28.0 - 15.0 * v))
    ddhv = v * (-24.0 + v * (84.0 - 60.0 * v)) / w
    return hp, dhp, ddhp, hv, dhv, ddhv


class EndCorrection:
    """The correction that takes a motion to ``goal`` at rest at its nominal end.

    Args:
        goal: the goal ``(n_dims,)``.
        end_position: the DMP's own position at the nominal end ``(n_dims,)``.
        end_velocity: its velocity there ``(n_dims,)``.
        duration_s: the nominal duration [s].
    """

    def __init__(
        self,
        goal: NDArray[np.float64],
        end_position: NDArray[np.float64],
        end_velocity: NDArray[np.float64],
        duration_s: float,
    ) -> None:
        self.goal = np.asarray(goal, dtype=np.float64)
        self.shortfall = self.goal - np.asarray(end_position, dtype=np.float64)
        self.velocity_shortfall = -np.asarray(end_velocity, dtype=np.float64)
        self.duration_s = float(duration_s)

    def apply(
        self,
        u: NDArray[np.float64],
        u_rate: NDArray[np.float64] | float,
        y: NDArray[np.float64],
        yd: NDArray[np.float64],
        ydd: NDArray[np.float64] | None = None,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64] | None]:
        """Corrected ``(y, yd, ydd)`` at normalised times ``u``.

        Args:
            u: normalised time(s), shape ``(m,)`` or ``()``.
            u_rate: ``du/dt`` [1/s] (``1 / tau`` when the phase is not stopped).
            y: positions ``(m, n)`` or ``(n,)``; ``yd`` and ``ydd`` alike.
            yd: velocities.
            ydd: accelerations, or ``None``.

        Returns:
            The corrected arrays; from ``u = 1`` on, the goal at rest.
        """
        if np.ndim(u) == 0 and np.ndim(u_rate) == 0 and np.ndim(y) == 1:
            return self._apply_one(float(u), float(u_rate), y, yd, ydd)
        tau, r, nu = self.duration_s, self.shortfall, self.velocity_shortfall
        hp, dhp, ddhp, hv, dhv, ddhv = hermite_blends(u)
        rate = np.asarray(u_rate, dtype=np.float64)
        col = (..., None)
        y_out = y + hp[col] * r + (hv * tau)[col] * nu
        yd_out = yd + (dhp * rate)[col] * r + (dhv * rate * tau)[col] * nu
        ydd_out = None
        if ydd is not None:
            ydd_out = (
                ydd
                + (ddhp * rate * rate)[col] * r
                + (ddhv * rate * rate * tau)[col] * nu
            )
        past = np.asarray(u, dtype=np.float64) >= 1.0
        if np.any(past):
            mask = past[col]
            y_out = np.where(mask, self.goal, y_out)
            yd_out = np.where(mask, 0.0, yd_out)
            if ydd_out is not None:
                ydd_out = np.where(mask, 0.0, ydd_out)
        return y_out, yd_out, ydd_out

    def _apply_one(
        self,
        u: float,
        rate: float,
        y: NDArray[np.float64],
        yd: NDArray[np.float64],
        ydd: NDArray[np.float64] | None,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64] | None]:
        """:meth:`apply` at one time: the blends in floats, the same operations."""
        tau, r, nu = self.duration_s, self.shortfall, self.velocity_shortfall
        if u >= 1.0:
            zero = np.zeros(np.shape(y))
            return self.goal.copy(), zero, None if ydd is None else zero.copy()
        hp, dhp, ddhp, hv, dhv, ddhv = _scalar_blends(u, END_SHARE)
        y_out = y + hp * r + (hv * tau) * nu
        yd_out = yd + (dhp * rate) * r + (dhv * rate * tau) * nu
        ydd_out = None
        if ydd is not None:
            ydd_out = ydd + (ddhp * rate * rate) * r + (ddhv * rate * rate * tau) * nu
        return y_out, yd_out, ydd_out
