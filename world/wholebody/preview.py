"""``preview_follow``: a follow goal run by the server's own control law, on the model.

A grasp is planned before anything moves (``skills/plan_grasp.py``). To predict
where the arm will be on the way in, the planner needs the configurations the
whole-body server will drive, not just some that put the hand on the path: the
5-joint arm plus the base are redundant, and the server resolves that its own way
(the base joins as the arm stretches, eqs. 3-5, ramped within the base's
acceleration limit). Solving each waypoint with the reach check put the forearm a
centimetre or more away from where the server took it (the dining table's mug at
0.28 m from the edge: planned 5.5 mm above the table top, driven onto it).

So the preview runs the goal's executor (:class:`FollowMotionExecutor`, the same
code and parameters the server runs) against :class:`KinematicRobot`: the robot's
joints and base as the commands move them, integrated exactly at the control
period, with the drivers' rules (joint speeds clipped and stopped at the position
limits; the base's velocity clipped and ramped within its acceleration limits)
and no dynamics: no servo lag, no contact, no safety stop. What it leaves out is
what the physics adds (the lift's sag under the arm's weight, the joints' tracking
lag), which the planner's margins must cover.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from world.robot.names import ARM_JOINTS, BASE_JOINTS, GRASP_SITE
from world.robot.readings import BasePose
from world.wholebody.context import ExecutorContext
from world.wholebody.executor import Finish
from world.wholebody.follow import FollowMotionExecutor
from world.wholebody.goals import FeedbackLog, FollowMotionGoal, MotionOutcome

if TYPE_CHECKING:
    # Type-only: at run time it would close an import cycle (the robot's spec
    # imports world.wholebody.params, whose package imports the server, and this).
    from world.robot.spec import RobotSpec

__all__ = ("KinematicRobot", "MotionPreview", "preview_follow")

FloatArray = NDArray[np.float64]


class KinematicRobot:
    """The robot's joints and base moved by their commands, without physics.

    It answers the reads and takes the commands a goal executor uses (the subset
    of :class:`world.robot.hsr.HSR` they touch); :meth:`advance` integrates one
    control period.

    Args:
        spec: the robot file (limits, speeds, accelerations).
        joint_names: the joints held, in the kinematics' order.
        positions: the starting positions by name (base as odometry) [m or rad].
        period_s: the control period [s].
        limits: position limits of the arm and head joints [m or rad].
    """

    def __init__(
        self,
        spec: RobotSpec,
        joint_names: Sequence[str],
        positions: Mapping[str, float],
        period_s: float,
        limits: Mapping[str, tuple[float, float]],
    ) -> None:
        self.spec = spec
        self._names = tuple(joint_names)
        self._index = {n: k for k, n in enumerate(self._names)}
        self._q = np.array([float(positions.get(n, 0.0)) for n in self._names])
        self._qd = np.zeros(len(self._names))
        self._period = period_s
        self._time = 0.0
        base = spec.base
        self._base_speed = np.array(
            [
                base.max_linear_speed_mps,
                base.max_linear_speed_mps,
                base.max_angular_speed_radps,
            ]
        )
        self._base_step = period_s * np.array(
            [
                base.max_linear_acceleration_mps2,
                base.max_linear_acceleration_mps2,
                base.max_angular_acceleration_radps2,
            ]
        )
        self._base_target = np.zeros(3)
        self._base_applied = np.zeros(3)
        self._limits = {j: limits[j] for j in self._names if j in limits}
        # Per period: the limited joints by index, and the arm's rows and speeds.
        self._limited = [
            (name, self._index[name], low, high)
            for name, (low, high) in self._limits.items()
        ]
        self._base_at = tuple(self._index[j] for j in BASE_JOINTS)
        self._arm = [
            (self._index[j], float(spec.servos[j].max_velocity)) for j in ARM_JOINTS
        ]
        #: The joints commanded past a limit in the latest period (on the real
        #: robot the servo pushes on the stop there, and its effort rises).
        self.pushed: tuple[str, ...] = ()

    # ------------------------------------------------------------- reads
    @property
    def time_s(self) -> float:
        """Time since the preview started [s]."""
        return self._time

    def joint_limits(self, joint: str) -> tuple[float, float]:
        """The joint's position limits [m or rad]."""
        return self._limits[joint]

    def velocity_limit(self, joint: str) -> float:
        """The joint's speed limit [m/s or rad/s]."""
        return float(self.spec.servos[joint].max_velocity)

    def joint_positions(self, names: Sequence[str]) -> FloatArray:
        """Positions of the named joints [m or rad], (n,)."""
        if names == self._names:  # every joint, in order: the executors' read
            return self._q.copy()
        return np.array([self._q[self._index[n]] for n in names])

    def positions(self) -> dict[str, float]:
        """Every joint's position by name [m or rad]."""
        return dict(zip(self._names, self._q.tolist(), strict=True))

    def base_pose(self) -> BasePose:
        """The base's pose in the odometry frame."""
        x, y, t = (float(self._q[self._index[j]]) for j in BASE_JOINTS)
        return BasePose(x_m=x, y_m=y, yaw_rad=t)

    def base_velocity_command(self) -> FloatArray:
        """The base velocity command (vx, vy, wz), clipped, in the base frame."""
        return self._base_target.copy()

    # ------------------------------------------------------------- commands
    def command_joint_velocities(self, velocities: Mapping[str, float]) -> None:
        """Joint rates [m/s or rad/s], clipped to each joint's speed limit."""
        for name, v in velocities.items():
            vmax = self.velocity_limit(name)
            self._qd[self._index[name]] = min(vmax, max(-vmax, float(v)))

    def command_arm_velocities(self, velocities: NDArray[np.float64]) -> None:
        """:meth:`command_joint_velocities` for the arm's joints, in their order."""
        qd = self._qd
        for (k, vmax), v in zip(self._arm, velocities.tolist(), strict=True):
            qd[k] = min(vmax, max(-vmax, v))

    def command_joint_positions(self, positions: Mapping[str, float]) -> None:
        """Position set points: reached in one period at most the speed limit."""
        for name, q in positions.items():
            k = self._index[name]
            rate = (float(q) - self._q[k]) / self._period
            vmax = self.velocity_limit(name)
            self._qd[k] = min(vmax, max(-vmax, rate))

    def command_base_velocity(
        self, vx_mps: float, vy_mps: float, wz_radps: float
    ) -> None:
        """The base-frame velocity command, clipped to the speed limits."""
        wanted = np.array([vx_mps, vy_mps, wz_radps], dtype=np.float64)
        self._base_target = np.clip(wanted, -self._base_speed, self._base_speed)

    def hold(self) -> None:
        """Stop every joint and the base command."""
        self._qd[:] = 0.0
        self._base_target[:] = 0.0

    # ------------------------------------------------------------- time
    def advance(self) -> None:
        """One control period: the joints at their rates, the base ramped."""
        self._base_applied = self._base_applied + np.clip(
            self._base_target - self._base_applied, -self._base_step, self._base_step
        )
        q, qd, dt = self._q, self._qd, self._period
        pushed = []
        for name, k, low, high in self._limited:
            wanted = q[k] + qd[k] * dt
            if wanted > high or wanted < low:
                pushed.append(name)
            q[k] = min(high, max(low, wanted))
        self.pushed = tuple(pushed)
        x, y, t = self._base_at
        c, s = math.cos(q[t]), math.sin(q[t])
        vx, vy, wz = self._base_applied
        q[x] += (c * vx - s * vy) * dt
        q[y] += (s * vx + c * vy) * dt
        q[t] += wz * dt
        self._time += dt


@dataclass(frozen=True, slots=True, kw_only=True)
class MotionPreview:
    """What the server would do with a follow goal, on the kinematic model.

    Attributes:
        outcome: how the goal would end (``succeeded``, ``unreachable``,
            ``tracking_error``, ``timeout``, ``joint_limit``).
        message: the executor's message.
        states: the joint positions every control period, the start first,
            ``(n, len(joint_names))`` in the kinematics' order [m or rad].
        joint_names: the order of ``states``' columns.
        grasp_points: the grasp point every period, ``(n, 3)`` in the world [m].
        pushed: the periods in which a joint was commanded past its limit, each
            with the joints: the real servo would push on its stop there.
    """

    outcome: MotionOutcome
    message: str
    states: FloatArray
    joint_names: tuple[str, ...]
    grasp_points: FloatArray
    pushed: tuple[tuple[int, tuple[str, ...]], ...] = ()

    def positions(self, k: int) -> dict[str, float]:
        """Period ``k``'s joint positions by name."""
        return dict(zip(self.joint_names, self.states[k].tolist(), strict=True))


def preview_follow(
    goal: FollowMotionGoal,
    positions: Mapping[str, float],
    *,
    context: ExecutorContext,
) -> MotionPreview:
    """Run ``goal`` from ``positions`` with the follow executor, on the model.

    Args:
        goal: the goal as it would be sent (its motion is stepped here: send a
            fresh one to the server).
        positions: the joint positions at the goal's start, by name.
        context: the server's executor context (its model, parameters, solver
            and reach check); its robot is replaced by a :class:`KinematicRobot`.

    Returns:
        The outcome and the configurations on the way.
    """
    kinematics = context.kinematics
    robot = KinematicRobot(
        context.hsr.spec,
        kinematics.joint_names,
        positions,
        context.params.period_s,
        context.joint_limits,
    )
    context = dataclasses.replace(context, hsr=robot)  # type: ignore[arg-type]
    feedback = FeedbackLog()
    executor = FollowMotionExecutor(context, goal, feedback)
    names = kinematics.joint_names
    states = [robot.joint_positions(names)]
    pushed: list[tuple[int, tuple[str, ...]]] = []
    finish: Finish | None = executor.start(0.0)
    while finish is None:
        finish = executor.step(robot.time_s)
        robot.advance()
        states.append(robot.joint_positions(names))
        if robot.pushed:
            pushed.append((len(states) - 1, robot.pushed))
    array = np.array(states)
    points = np.array(
        [
            kinematics.placement(GRASP_SITE, kinematics.configuration_vector(s))[:3, 3]
            for s in array
        ]
    )
    return MotionPreview(
        outcome=finish.outcome,
        message=finish.message,
        states=array,
        joint_names=tuple(names),
        grasp_points=points,
        pushed=tuple(pushed),
    )
