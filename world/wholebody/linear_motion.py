r"""A straight-line minimum-jerk motion: the simplest :class:`MotionSource`.

Used for the last centimetres of a grasp (the original implementation ran the
primitive to a point 0.10 m behind the object, then moved straight to it) and for
retreats. The position follows the minimum-jerk profile (Flash & Hogan 1985)

.. math::
    y(s) = y_0 + (g - y_0)(10 s^3 - 15 s^4 + 6 s^5), \quad s = t / T,

which starts and ends at rest.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ("LinearMotion", "min_jerk", "min_jerk_rate")

FloatArray = NDArray[np.float64]


class LinearMotion:
    """Minimum-jerk straight line from start to goal (a ``MotionSource``).

    Args:
        n_dims: number of dimensions (3 for a position).
    """

    def __init__(self, n_dims: int = 3) -> None:
        if n_dims < 1:
            raise ValueError(f"n_dims must be positive, got {n_dims}")
        self._n = n_dims
        self._start = np.zeros(n_dims)
        self._goal = np.zeros(n_dims)
        self._duration = 1.0
        self._t = 0.0

    @property
    def n_dims(self) -> int:
        """Number of dimensions stepped."""
        return self._n

    @property
    def phase(self) -> float:
        """``1 - t / T``, clipped at 0."""
        return max(0.0, 1.0 - self._t / self._duration)

    @property
    def finished(self) -> bool:
        """Whether the duration has elapsed."""
        return self._t >= self._duration - 1e-12

    def begin(self, start: FloatArray, goal: FloatArray, duration_s: float) -> None:
        """Start from ``start`` to ``goal`` (each ``(n_dims,)``) over ``duration_s``.

        Raises:
            ValueError: a wrong shape or a non-positive duration.
        """
        start = np.asarray(start, dtype=np.float64)
        goal = np.asarray(goal, dtype=np.float64)
        if start.shape != (self._n,) or goal.shape != (self._n,):
            raise ValueError(f"start and goal must have shape ({self._n},)")
        if duration_s <= 0.0:
            raise ValueError(f"duration_s must be positive, got {duration_s}")
        self._start, self._goal = start.copy(), goal.copy()
        self._duration = float(duration_s)
        self._t = 0.0

    def set_goal(self, goal: FloatArray) -> None:
        """Move the goal; the remaining path bends towards it continuously.

        The path is re-based so that the current planned position is kept: the new
        start is chosen so that ``y(s)`` at the current ``s`` is unchanged.
        """
        goal = np.asarray(goal, dtype=np.float64)
        s = self._s()
        blend = min_jerk(s)
        current = self._start + (self._goal - self._start) * blend
        if blend < 1.0:
            self._start = (current - goal * blend) / (1.0 - blend)
        self._goal = goal.copy()

    def step(
        self, dt_s: float, executed: FloatArray | None = None
    ) -> tuple[FloatArray, FloatArray]:
        """Advance by ``dt_s`` [s]; return planned position and velocity.

        ``executed`` is accepted for the protocol and not used: a straight line
        does not stop its phase.
        """
        del executed
        self._t = min(self._t + dt_s, self._duration)
        s = self._s()
        delta = self._goal - self._start
        position = self._start + delta * min_jerk(s)
        velocity = delta * min_jerk_rate(s) / self._duration
        return position, velocity

    def _s(self) -> float:
        return min(1.0, self._t / self._duration)


def min_jerk(s: float) -> float:
    """Minimum-jerk blend ``10 s^3 - 15 s^4 + 6 s^5`` of ``s`` in [0, 1]."""
    return float(s**3 * (10.0 - 15.0 * s + 6.0 * s * s))


def min_jerk_rate(s: float) -> float:
    """Derivative of :func:`min_jerk` with respect to ``s``."""
    return float(30.0 * s * s * (1.0 - s) ** 2)
