r"""``BasePathExecutor``: drive the base along a path of waypoints (pure pursuit).

The path is the polyline through the goal's waypoints, with arc length
:math:`s \in [0, S]`. Each control period the base position :math:`p` is
projected on the polyline, at :math:`s_p` (searched forward from the last
projection only, so a path that passes near itself is followed in order), and
the *carrot* is the point of the path ``lookahead_m`` (:math:`\ell`) further on,
the goal position once that is past the end:

.. math::

    c = \gamma\bigl(\min(s_p + \ell,\; S)\bigr), \qquad
    e_\perp = \lVert p - \gamma(s_p) \rVert,

with :math:`e_\perp` the cross-track error. The desired world-frame velocity
points at the carrot, its speed limited as a base pose goal's by the distance
still to go, :math:`d = \max(S - s_p,\; \lVert g - p \rVert)` (:math:`g` the goal
position), so the base slows to stop at the goal and not at the waypoints:

.. math::

    v^\ast = \frac{c - p}{\lVert c - p \rVert}
        \min\left(v_{\max},\; K_p d,\; \sqrt{2 a_{\max} d}\right), \qquad
    v_k = v_{k-1} + \operatorname{clip}_{a_{\max} T}\left(v^\ast - v_{k-1}\right),

the command ramped so that it changes by at most :math:`a_{\max} T` per control
period :math:`T` (:math:`v_{\max}` the robot file's ``base`` speed limit, or the
goal's ``max_speed_mps`` if lower; :math:`a_{\max}` its acceleration limit). The
heading turns towards the direction of travel (the carrot's bearing) while
driving, when ``face_travel``, and to the goal heading once the carrot has
reached the goal, within :math:`\ell` of it, where the law is a base pose goal's
(from the start otherwise), at the rate

.. math::

    \omega = \operatorname{sign}(e_\psi)
        \min\left(\omega_{\max},\; K_\psi |e_\psi|,\;
        \sqrt{2 \alpha_{\max} |e_\psi|}\right).

(:math:`K_p`, :math:`K_\psi`: ``base_position_gain`` and ``base_yaw_gain`` of the
server's parameters, as for a base pose goal.) The goal succeeds once the base is
within both tolerances of the goal pose and slower than
``base_settle_speed_mps``; it fails with ``tracking_error`` when
:math:`e_\perp` exceeds ``tracking_limit_m`` (already at the start, before moving,
for a path that does not start where the base is), and with ``timeout`` past its
budget.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from world.rotations import wrap_angle
from world.wholebody._vector import norm
from world.wholebody.context import ExecutorContext
from world.wholebody.executor import Finish, GoalExecutor
from world.wholebody.goals import BasePathGoal, FeedbackLog, MotionOutcome

__all__ = ("TIMEOUT_MARGIN_S", "BasePathExecutor", "Polyline")

FloatArray = NDArray[np.float64]

#: A goal without ``timeout_s`` gets twice its path's length at its speed limit
#: plus this [s].
TIMEOUT_MARGIN_S = 15.0


class Polyline:
    """A path through 2-D waypoints, by arc length.

    Args:
        waypoints_xy_m: the waypoints (n, 2) [m]; consecutive repeats are dropped.
    """

    def __init__(self, waypoints_xy_m: FloatArray) -> None:
        points = np.asarray(waypoints_xy_m, dtype=np.float64).reshape(-1, 2)
        keep = np.ones(len(points), dtype=bool)
        keep[1:] = np.any(np.diff(points, axis=0) != 0.0, axis=1)
        points = points[keep]
        self._start = points[:-1]
        self._delta = np.diff(points, axis=0)
        self._length = np.sqrt(np.einsum("ij,ij->i", self._delta, self._delta))
        self._s0 = np.concatenate(([0.0], np.cumsum(self._length)))[:-1]
        self._end: FloatArray = points[-1].copy()
        self.length_m = float(self._length.sum())

    @property
    def end_xy_m(self) -> FloatArray:
        """The path's last point (2,) [m]."""
        end: FloatArray = self._end.copy()
        return end

    def point_at(self, s_m: float) -> FloatArray:
        """The point at arc length ``s_m`` (clamped to the path) (2,) [m]."""
        if self._length.size == 0 or s_m >= self.length_m:
            return self.end_xy_m
        i = max(int(np.searchsorted(self._s0, s_m, side="right")) - 1, 0)
        t = min(max((s_m - float(self._s0[i])) / float(self._length[i]), 0.0), 1.0)
        point: FloatArray = self._start[i] + t * self._delta[i]
        return point

    def project(
        self, point_xy_m: FloatArray, s_min_m: float, s_max_m: float
    ) -> tuple[float, float]:
        """The path's point nearest to ``point_xy_m`` with arc length in a window.

        Args:
            point_xy_m: the point (2,) [m].
            s_min_m: the window's start (arc length) [m].
            s_max_m: the window's end [m].

        Returns:
            ``(s, distance)``: the nearest point's arc length and its distance [m]
            (the smaller arc length of equally near points).
        """
        if self._length.size == 0:
            return 0.0, norm(point_xy_m - self._end)
        s_min = min(max(s_min_m, 0.0), self.length_m)
        s_max = min(max(s_max_m, s_min), self.length_m)
        inside = (self._s0 <= s_max) & (self._s0 + self._length >= s_min)
        s0, length = self._s0[inside], self._length[inside]
        start, delta = self._start[inside], self._delta[inside]
        t = np.einsum("ij,ij->i", point_xy_m - start, delta) / (length * length)
        t = np.clip(
            t,
            np.clip((s_min - s0) / length, 0.0, 1.0),
            np.clip((s_max - s0) / length, 0.0, 1.0),
        )
        offset = start + t[:, None] * delta - point_xy_m
        distance = np.einsum("ij,ij->i", offset, offset)
        k = int(np.argmin(distance))
        return float(s0[k] + t[k] * length[k]), math.sqrt(float(distance[k]))


class BasePathExecutor(GoalExecutor[BasePathGoal]):
    """Drives the base along a :class:`BasePathGoal`; the arm is left as it is.

    Args:
        context: the robot, its model and the control settings.
        goal: the path, the final heading and the tolerances.
        feedback: the goal's feedback history, to append to.
    """

    def __init__(
        self,
        context: ExecutorContext,
        goal: BasePathGoal,
        feedback: FeedbackLog,
    ) -> None:
        super().__init__(context, goal, feedback)
        limits = self._hsr.spec.base
        self._path = Polyline(np.array(goal.waypoints_xy_m))
        self._speed_mps = min(
            limits.max_linear_speed_mps,
            goal.max_speed_mps if goal.max_speed_mps is not None else math.inf,
        )
        self._timeout_s = (
            goal.timeout_s
            if goal.timeout_s is not None
            else 2.0 * self._path.length_m / self._speed_mps + TIMEOUT_MARGIN_S
        )
        self._window_m = goal.lookahead_m + goal.tracking_limit_m
        self._s_m = 0.0
        self._v_world = np.zeros(2)
        self._turning_to_goal = not goal.face_travel
        self._cross_track_m = math.nan

    @property
    def path_length_m(self) -> float:
        """Length of the goal's path [m]."""
        return self._path.length_m

    @property
    def timeout_s(self) -> float:
        """The goal's sim-time budget [s] (its own, or the default)."""
        return self._timeout_s

    def start(self, time_s: float) -> Finish | None:
        """Find the base on the path; refuse a path that starts away from it.

        Args:
            time_s: sim time the goal starts [s].

        Returns:
            ``tracking_error`` when the base is farther than ``tracking_limit_m``
            from the path's beginning (before moving), else ``None``.
        """
        self._t0 = time_s
        pose = self._hsr.base_pose()
        here = np.array([pose.x_m, pose.y_m])
        self._s_m, self._cross_track_m = self._path.project(here, 0.0, self._window_m)
        self._error = norm(self._path.end_xy_m - here)
        # Ramp from what the base is commanded now (a preempted base goal's).
        vx, vy, _ = self._hsr.base_velocity_command()
        c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
        self._v_world = np.array([c * vx - s * vy, s * vx + c * vy])
        if self._cross_track_m > self._goal.tracking_limit_m:
            return Finish(
                outcome=MotionOutcome.TRACKING_ERROR,
                message=f"base {self._cross_track_m:.3f} m from the path's start "
                f"(limit {self._goal.tracking_limit_m:.3f} m)",
                error_m=self._error,
            )
        return None

    def step(self, time_s: float) -> Finish | None:
        """Command the base towards the carrot and judge the goal.

        Args:
            time_s: sim time [s].

        Returns:
            ``succeeded``, ``tracking_error`` or ``timeout`` when the goal is over,
            else ``None``.
        """
        goal, hsr, p, path = self._goal, self._hsr, self._params, self._path
        limits = hsr.spec.base
        pose = hsr.base_pose()
        here = np.array([pose.x_m, pose.y_m])
        self._s_m, cross_track = path.project(
            here, self._s_m, self._s_m + self._window_m
        )
        self._cross_track_m = cross_track
        carrot = path.point_at(self._s_m + goal.lookahead_m)
        goal_xy = path.end_xy_m
        distance = norm(goal_xy - here)
        to_go = max(path.length_m - self._s_m, distance)
        to_carrot = carrot - here
        carrot_distance = norm(to_carrot)
        # Fastest speed that can still stop at the goal within the acceleration.
        accel = limits.max_linear_acceleration_mps2
        speed = min(
            self._speed_mps,
            p.base_position_gain * to_go,
            math.sqrt(2.0 * accel * to_go),
        )
        desired = (
            to_carrot / carrot_distance * speed
            if carrot_distance > 1e-9
            else np.zeros(2)
        )
        change = desired - self._v_world
        change_norm = norm(change)
        if change_norm > accel * self._period:
            change *= accel * self._period / change_norm
        self._v_world = self._v_world + change
        if path.length_m - self._s_m <= goal.lookahead_m or carrot_distance < 1e-9:
            # The carrot is the goal: the rest is a base pose goal, final heading
            # and all (turning while the base slows down, not after it stopped).
            self._turning_to_goal = True
        heading = (
            goal.yaw_rad
            if self._turning_to_goal
            else math.atan2(float(to_carrot[1]), float(to_carrot[0]))
        )
        yaw_error = wrap_angle(heading - pose.yaw_rad)
        wz = math.copysign(
            min(
                limits.max_angular_speed_radps,
                p.base_yaw_gain * abs(yaw_error),
                math.sqrt(
                    2.0 * limits.max_angular_acceleration_radps2 * abs(yaw_error)
                ),
            ),
            yaw_error,
        )
        c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
        vx, vy = self._v_world
        hsr.command_base_velocity(c * vx + s * vy, -s * vx + c * vy, wz)
        self._log(carrot, here, cross_track)
        self._error = distance
        final_yaw_error = wrap_angle(goal.yaw_rad - pose.yaw_rad)
        moving = norm(hsr.base_velocity()[:2])
        elapsed = time_s - self._t0
        if (
            distance < goal.tolerance_m
            and abs(final_yaw_error) < goal.tolerance_rad
            and moving < p.base_settle_speed_mps
        ):
            return Finish(
                outcome=MotionOutcome.SUCCEEDED,
                message=f"base within {distance * 1000:.1f} mm and "
                f"{math.degrees(abs(final_yaw_error)):.2f} deg of the path's goal",
                error_m=distance,
            )
        if cross_track > goal.tracking_limit_m:
            return Finish(
                outcome=MotionOutcome.TRACKING_ERROR,
                message=f"base {cross_track:.3f} m from the path "
                f"{self._s_m:.2f} m along it (limit {goal.tracking_limit_m:.3f} m)",
                error_m=distance,
            )
        if elapsed > self._timeout_s:
            return Finish(
                outcome=MotionOutcome.TIMEOUT,
                message=f"base {distance:.3f} m / "
                f"{math.degrees(abs(final_yaw_error)):.1f} deg from the path's goal "
                f"after {elapsed:.1f} s",
                error_m=distance,
            )
        return None

    def _log(self, carrot: FloatArray, here: FloatArray, cross_track_m: float) -> None:
        """Append this period's feedback: the carrot, the base, the cross-track.

        Built here rather than with :meth:`GoalExecutor._feedback`, which has no
        cross-track error to give.
        """
        length = self._path.length_m
        self._feedback_log.append(
            self._hsr.time_s,
            np.array([carrot[0], carrot[1], 0.0]),
            np.array([here[0], here[1], 0.0]),
            1.0,
            math.nan,
            self._hsr.base_velocity_command(),
            (length - self._s_m) / length if length > 0.0 else 0.0,
            cross_track_m,
        )
