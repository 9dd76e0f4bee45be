"""``BaseTravel``: how far the base has driven, summed from its odometry poses.

The distance is the length of the polyline through the base positions it is
given (x-y only: turning on the spot is no travel), so it depends on how often it
is updated: once per control period or once per tick.
"""

from __future__ import annotations

import math

from world.robot.readings import BasePose

__all__ = ("BaseTravel",)


class BaseTravel:
    """Accumulates the x-y distance the base travels between resets.

    Before the first :meth:`reset`, the first :meth:`update` only records where
    the base is.
    """

    def __init__(self) -> None:
        self._distance_m = 0.0
        self._last_xy: tuple[float, float] | None = None

    @property
    def distance_m(self) -> float:
        """Distance travelled since the last :meth:`reset` [m]."""
        return self._distance_m

    def reset(self, pose: BasePose) -> None:
        """Start counting from zero at ``pose``.

        Args:
            pose: the base pose now, in the odometry frame.
        """
        self._distance_m = 0.0
        self._last_xy = (pose.x_m, pose.y_m)

    def update(self, pose: BasePose) -> None:
        """Add the straight-line distance from the last pose to ``pose``.

        Args:
            pose: the base pose now, in the odometry frame.
        """
        self.update_xy(pose.x_m, pose.y_m)

    def update_xy(self, x_m: float, y_m: float) -> None:
        """:meth:`update` from the odometry's x and y alone [m].

        Args:
            x_m: the base's x now, in the odometry frame [m].
            y_m: its y [m].
        """
        if self._last_xy is not None:
            # Plain floats: numpy's overhead is several microseconds per call on a
            # 2-vector, and this runs every control period.
            dx, dy = x_m - self._last_xy[0], y_m - self._last_xy[1]
            self._distance_m += math.sqrt(dx * dx + dy * dy)
        self._last_xy = (x_m, y_m)
