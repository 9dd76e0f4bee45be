r"""``BasePoseExecutor``: drive the base to a pose within its speed and acceleration.

Each control period the base gets a world-frame velocity towards the goal position
and a turn rate towards the goal heading, each the smallest of its speed limit, a
proportional term and the fastest speed that can still stop at the goal,

.. math::

    v = \min\left(v_{\max},\; K_p d,\; \sqrt{2 a_{\max} d}\right),

with :math:`d` the remaining distance (or heading error) and the limits of the
robot file's ``base:``. The goal succeeds once the base is within both tolerances
and slower than ``base_settle_speed_mps``.
"""

from __future__ import annotations

import math

import numpy as np

from world.rotations import rotation_z, wrap_angle
from world.wholebody._vector import norm
from world.wholebody.executor import Finish, GoalExecutor
from world.wholebody.goals import BasePoseGoal, MotionOutcome

__all__ = ("BasePoseExecutor",)


class BasePoseExecutor(GoalExecutor[BasePoseGoal]):
    """Drives the base to a :class:`BasePoseGoal`; the arm is left as it is.

    Args:
        context: the robot, its model and the control settings.
        goal: the target pose and tolerances.
        feedback: the goal's feedback history, to append to.
    """

    def start(self, time_s: float) -> Finish | None:
        """Note the start time; a base goal always starts.

        Args:
            time_s: sim time the goal starts [s].

        Returns:
            ``None``.
        """
        self._t0 = time_s
        return None

    def step(self, time_s: float) -> Finish | None:
        """Command the base towards the pose and judge the goal.

        Args:
            time_s: sim time [s].

        Returns:
            ``succeeded`` or ``timeout`` when the goal is over, else ``None``.
        """
        goal, hsr, p = self._goal, self._hsr, self._params
        limits = hsr.spec.base
        pose = hsr.base_pose()
        delta = np.array([goal.x_m - pose.x_m, goal.y_m - pose.y_m])
        distance = norm(delta)
        yaw_error = wrap_angle(goal.yaw_rad - pose.yaw_rad)
        # Fastest speed that can still stop at the goal within the acceleration.
        speed = min(
            limits.max_linear_speed_mps,
            p.base_position_gain * distance,
            math.sqrt(2.0 * limits.max_linear_acceleration_mps2 * distance),
        )
        v_world = delta / distance * speed if distance > 1e-9 else np.zeros(2)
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
        v_base = rotation_z(pose.yaw_rad)[:2, :2].T @ v_world
        hsr.command_base_velocity(float(v_base[0]), float(v_base[1]), wz)
        target = np.array([goal.x_m, goal.y_m, 0.0])
        here = np.array([pose.x_m, pose.y_m, 0.0])
        self._feedback(target, here)
        self._error = distance
        moving = norm(hsr.base_velocity()[:2])
        elapsed = time_s - self._t0
        if (
            distance < goal.tolerance_m
            and abs(yaw_error) < goal.tolerance_rad
            and moving < p.base_settle_speed_mps
        ):
            return Finish(
                outcome=MotionOutcome.SUCCEEDED,
                message=f"base within {distance * 1000:.1f} mm and "
                f"{math.degrees(abs(yaw_error)):.2f} deg of the goal",
                error_m=distance,
            )
        if elapsed > goal.timeout_s:
            return Finish(
                outcome=MotionOutcome.TIMEOUT,
                message=f"base {distance:.3f} m / "
                f"{math.degrees(abs(yaw_error)):.1f} deg from the goal after "
                f"{elapsed:.1f} s",
                error_m=distance,
            )
        return None
