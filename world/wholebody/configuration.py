r"""``ArmConfigurationExecutor``: arm (and head) joints to a configuration, together.

Like a joint trajectory controller: every joint follows one minimum-jerk profile
(Flash & Hogan 1985) of a common duration, so all arrive together and no joint
sweeps the hand through the table while a slower one is still on its way. The
duration is the shortest that keeps every joint within its speed and acceleration
limits,

.. math::

    T = \max_j \left(\frac{1.875\,|\Delta q_j|}{\dot q_{j,\max}},\;
        \sqrt{\frac{5.774\,|\Delta q_j|}{\ddot q_{j,\max}}}\right),

and at least one control period. Each period the joints get the profile's rate
plus a proportional correction towards the profile; at its end, the targets as
position set points.
"""

from __future__ import annotations

import math

import numpy as np

from world.errors import WorldError
from world.robot.names import ARM_JOINTS, HEAD_JOINTS
from world.wholebody.context import ExecutorContext
from world.wholebody.executor import Finish, GoalExecutor
from world.wholebody.goals import ArmConfigurationGoal, FeedbackLog, MotionOutcome
from world.wholebody.linear_motion import min_jerk, min_jerk_rate
from world.wholebody.stall import StallDetector

__all__ = ("ArmConfigurationExecutor",)

#: Arm configuration goals stall when no joint moved this much over the window
#: [m or rad].
_CONFIG_STALL_RAD = 0.002
#: Joint-space tracking gain of configuration goals [1/s].
_CONFIG_GAIN = 5.0
#: Peak rate and peak acceleration of a minimum-jerk profile, per unit distance
#: and duration: 1.875 / T and 5.774 / T^2 (Flash & Hogan 1985).
_MIN_JERK_PEAK_RATE = 1.875
_MIN_JERK_PEAK_ACCEL = 5.7735
#: The joints a configuration goal may name.
_MOVABLE = (*ARM_JOINTS, *HEAD_JOINTS)


class ArmConfigurationExecutor(GoalExecutor[ArmConfigurationGoal]):
    """Moves the named joints to an :class:`ArmConfigurationGoal` on one profile.

    Args:
        context: the robot, its model and the control settings.
        goal: the target joint positions and tolerances.
        feedback: the goal's feedback history, to append to.

    Raises:
        WorldError: the goal names a joint the server cannot move (only arm and
            head joints).
    """

    def __init__(
        self,
        context: ExecutorContext,
        goal: ArmConfigurationGoal,
        feedback: FeedbackLog,
    ) -> None:
        unknown = [j for j in goal.positions if j not in _MOVABLE]
        if unknown:
            raise WorldError(
                f"configuration {goal.name!r} names joints the server cannot move: "
                f"{unknown}; valid choices: {', '.join(_MOVABLE)}"
            )
        super().__init__(context, goal, feedback)
        self._joints = tuple(goal.positions)
        self._target = np.array([goal.positions[j] for j in self._joints])
        self._start = np.zeros(0)
        self._delta = np.zeros(0)
        self._duration = 1.0
        self._stall = StallDetector(context.params.stall_window_s, _CONFIG_STALL_RAD)

    def start(self, time_s: float) -> Finish | None:
        """Refuse targets outside the joint limits, else plan the common profile.

        Args:
            time_s: sim time the goal starts [s].

        Returns:
            ``joint_limit`` when a target is outside its joint's range, else
            ``None``.
        """
        goal, hsr = self._goal, self._hsr
        self._t0 = time_s
        outside = [
            j for j, v in goal.positions.items() if not _within(v, hsr.joint_limits(j))
        ]
        if outside:
            return Finish(
                outcome=MotionOutcome.JOINT_LIMIT,
                message=f"configuration {goal.name!r} puts {', '.join(outside)} "
                "outside their limits",
                error_m=math.inf,
            )
        joints = self._joints
        self._start = hsr.joint_positions(joints)
        self._delta = self._target - self._start
        vmax = np.array([hsr.velocity_limit(j) for j in joints])
        amax = np.array([hsr.spec.servos[j].max_acceleration for j in joints])
        span = np.abs(self._delta)
        self._duration = max(
            self._period,
            float(np.max(_MIN_JERK_PEAK_RATE * span / vmax, initial=0.0)),
            float(np.max(np.sqrt(_MIN_JERK_PEAK_ACCEL * span / amax), initial=0.0)),
        )
        return None

    def step(self, time_s: float) -> Finish | None:
        """Command the joints along the profile and judge the goal.

        Args:
            time_s: sim time [s].

        Returns:
            ``succeeded``, ``timeout`` or ``collision`` (a joint blocked short of
            its target) when the goal is over, else ``None``.
        """
        goal, hsr, joints = self._goal, self._hsr, self._joints
        current = hsr.joint_positions(joints)
        elapsed = time_s - self._t0
        s = min(1.0, (elapsed + self._period) / self._duration)
        blend, rate = min_jerk(s), min_jerk_rate(s) / self._duration
        planned = self._start + self._delta * blend
        if s < 1.0:
            command = self._delta * rate + _CONFIG_GAIN * (planned - current)
            hsr.command_joint_velocities(
                dict(zip(joints, command.tolist(), strict=True))
            )
        else:
            hsr.command_joint_positions(dict(goal.positions))
        errors = np.abs(current - self._target)
        self._error = error = float(errors.max()) if errors.size else 0.0
        # The grasp point as feedback: located from this reading when read.
        context = self._context
        self._feedback_log.append_located(
            hsr.time_s,
            context.grasp_point_pose_at,
            context.joint_vector(),
            hsr.base_velocity_command(),
        )
        if error < goal.tolerance:
            return Finish(
                outcome=MotionOutcome.SUCCEEDED,
                message=f"reached {goal.name!r} (largest joint error {error:.4f})",
                error_m=error,
            )
        if elapsed > goal.timeout_s:
            k = int(np.argmax(errors))
            return Finish(
                outcome=MotionOutcome.TIMEOUT,
                message=f"{goal.name!r} not reached after {elapsed:.1f} s "
                f"({joints[k]} off by {errors[k]:.3f})",
                error_m=error,
            )
        if s >= 1.0 and self._stall.stalled(time_s, error):
            # Every target is within its limits (checked at the start), so a joint
            # that stops short is blocked: a collision sensed as following error,
            # the way the real robot's servos detect one.
            k = int(np.argmax(errors))
            return Finish(
                outcome=MotionOutcome.COLLISION,
                message=f"{goal.name!r}: {joints[k]} blocked {errors[k]:.3f} from "
                "its target (following error)",
                error_m=error,
            )
        return None


def _within(value: float, limits: tuple[float, float]) -> bool:
    return limits[0] - 1e-9 <= value <= limits[1] + 1e-9
