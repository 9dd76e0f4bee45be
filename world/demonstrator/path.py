"""The demonstrator's path: waypoints interpolated smoothly into poses over time.

Each coordinate is interpolated piecewise by quintic Hermite polynomials
(``scipy.interpolate.BPoly.from_derivatives``): through every waypoint, with the
velocity there from the shape-preserving PCHIP slopes (Fritsch and Carlson 1980: no
overshoot between waypoints, zero at a local extremum), zero velocity at both ends
and zero acceleration at every waypoint. The path is therefore twice continuously
differentiable, starts and ends at rest (two waypoints give the minimum-jerk
motion), and does not swing past a waypoint the hand should stop at.
Orientations are interpolated the same way in the rotation vector of each waypoint
relative to the first,
``r_k = log(R_0^T R_k)``, and mapped back by ``R(t) = R_0 exp(r(t))``: smooth, and
exact at the waypoints, for turns below half a turn from the first waypoint.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import BPoly, PchipInterpolator
from scipy.spatial.transform import Rotation

from world.demonstrator.spec import WaypointSpec

__all__ = ("DemonstratorPath",)


class DemonstratorPath:
    """Poses of a frame at any time, from timed waypoints.

    Args:
        waypoints: at least two, times starting at 0 and increasing.

    Raises:
        ValueError: fewer than two waypoints or times that do not increase.
    """

    def __init__(self, waypoints: Sequence[WaypointSpec]) -> None:
        t = np.array([w.t_s for w in waypoints], dtype=np.float64)
        if t.size < 2 or np.any(np.diff(t) <= 0.0):
            raise ValueError("need two or more waypoints with increasing times")
        xyz = np.array([w.xyz_m for w in waypoints], dtype=np.float64)
        rotations = Rotation.from_euler(
            "xyz", [w.rpy_deg for w in waypoints], degrees=True
        )
        self._R0 = rotations[0]
        rotvec = (self._R0.inv() * rotations).as_rotvec()
        self._t = t
        self._position = _interpolant(t, xyz)
        self._rotation = _interpolant(t, rotvec)

    @property
    def duration_s(self) -> float:
        """Time of the last waypoint [s]."""
        return float(self._t[-1])

    def _clip(self, t_s: ArrayLike) -> NDArray[np.float64]:
        return np.clip(np.asarray(t_s, dtype=np.float64), 0.0, self._t[-1])

    def positions(self, t_s: ArrayLike) -> NDArray[np.float64]:
        """Positions at times ``t_s`` (n,), held before 0 and after the end, (n, 3)."""
        return np.asarray(self._position(np.atleast_1d(self._clip(t_s))))

    def rotations(self, t_s: ArrayLike) -> Rotation:
        """Orientations at times ``t_s`` (n,) (held outside the path's time span)."""
        r = np.asarray(self._rotation(np.atleast_1d(self._clip(t_s))))
        return self._R0 * Rotation.from_rotvec(r)

    def pose(self, t_s: float) -> NDArray[np.float64]:
        """The pose at ``t_s`` as a (4, 4) homogeneous transform."""
        T = np.eye(4)
        T[:3, :3] = self.rotations([t_s])[0].as_matrix()
        T[:3, 3] = self.positions([t_s])[0]
        return T

    def poses(self, t_s: ArrayLike) -> NDArray[np.float64]:
        """Poses at times ``t_s`` (n,), (n, 4, 4)."""
        t = np.atleast_1d(np.asarray(t_s, dtype=np.float64))
        T = np.tile(np.eye(4), (t.size, 1, 1))
        T[:, :3, :3] = self.rotations(t).as_matrix()
        T[:, :3, 3] = self.positions(t)
        return T


def _interpolant(t: NDArray[np.float64], y: NDArray[np.float64]) -> BPoly:
    """Quintic Hermite interpolant of ``y`` (n, d): PCHIP slopes, at rest at ends."""
    # PCHIP divides by the secant slopes; a flat stretch (a coordinate that stays
    # put) gives 1/0 = inf on the way to its correct zero slope.
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        slopes = PchipInterpolator(t, y, axis=0).derivative()(t)
    slopes[0] = 0.0
    slopes[-1] = 0.0
    # BPoly wants, per breakpoint, the value and derivatives stacked along axis 1.
    derivatives = np.stack([y, slopes, np.zeros_like(y)], axis=1)  # (n, 3, d)
    return BPoly.from_derivatives(t, derivatives)
