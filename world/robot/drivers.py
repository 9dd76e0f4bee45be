"""The simulated robot's low-level drivers, run at the robot's driver rate (100 Hz).

They turn commands into actuator inputs the way the real robot's controllers do:

* base: a base-frame velocity command, clipped to the speed limits and ramped within
  the acceleration limits, rotated into the odometry frame for the base servos;
* arm and head joints: a velocity command goes straight to the joint's velocity servo;
  a position command is followed at up to the joint's speed limit;
* gripper: a width is followed at up to the motor's speed limit, or a grip force is
  held (effort mode), always within the motor's torque limit.

A command issued at a tick time (by a controller running at the same rate) takes effect
for the period starting then, not one period later.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from world.errors import UnknownNameError
from world.robot.names import ARM_JOINTS, BASE_JOINTS, GRIPPER_JOINT, HEAD_JOINTS
from world.robot.spec import RobotSpec

if TYPE_CHECKING:
    # Type-only: importing these at run time would close an import cycle
    # (world.sim and the robot's spec import world.robot and world.wholebody).
    from world.sim import Sim


__all__ = (
    "COMMANDABLE_JOINTS",
    "BaseDriver",
    "FollowingErrorLimit",
    "GripperDriver",
    "HSRDrivers",
    "JointDriver",
)

#: Joints that take joint commands (the base takes base-frame velocities instead).
COMMANDABLE_JOINTS: tuple[str, ...] = (*ARM_JOINTS, *HEAD_JOINTS)


def _clip(value: float, low: float, high: float) -> float:
    return low if value < low else high if value > high else value


class BaseDriver:
    """Holonomic base: base-frame velocity in, odometry-frame servo rates out."""

    def __init__(self, sim: Sim, robot: RobotSpec) -> None:
        self._sim = sim
        limits = robot.base
        self._max_speed = (
            limits.max_linear_speed_mps,
            limits.max_linear_speed_mps,
            limits.max_angular_speed_radps,
        )
        period = robot.driver_period_s
        self._max_step = (
            limits.max_linear_acceleration_mps2 * period,
            limits.max_linear_acceleration_mps2 * period,
            limits.max_angular_acceleration_radps2 * period,
        )
        ix = sim.index
        self._ctrl = tuple(ix.actuator_id(j) for j in BASE_JOINTS)
        self._yaw_adr = ix.qpos_adr(BASE_JOINTS[2])
        self.reset()

    def stop_now(self) -> None:
        """Zero command and zero applied velocity, without the deceleration ramp."""
        self.reset()

    def reset(self) -> None:
        """Stop: zero command and zero applied velocity."""
        self._target = [0.0, 0.0, 0.0]
        self._applied = [0.0, 0.0, 0.0]
        self._before = [0.0, 0.0, 0.0]
        self._tick_step = -1
        self._write()

    @property
    def target(self) -> NDArray[np.float64]:
        """Commanded (vx [m/s], vy [m/s], wz [rad/s]) in the base frame, clipped."""
        return np.array(self._target)

    @property
    def applied(self) -> NDArray[np.float64]:
        """Velocity applied this period after the acceleration ramp (base frame)."""
        return np.array(self._applied)

    def command(self, vx_mps: float, vy_mps: float, wz_radps: float) -> None:
        """Set the base-frame velocity command (clipped to the speed limits)."""
        self._target = [
            _clip(float(v), -limit, limit)
            for v, limit in zip(
                (vx_mps, vy_mps, wz_radps), self._max_speed, strict=True
            )
        ]
        if self._sim.step_index == self._tick_step:
            self._ramp()  # same instant as the tick: redo this period's ramp

    def tick(self) -> None:
        """Start a new period: ramp from the last period's velocity."""
        self._before = self._applied
        self._tick_step = self._sim.step_index
        self._ramp()

    def _ramp(self) -> None:
        self._applied = [
            b + _clip(t - b, -step, step)
            for t, b, step in zip(
                self._target, self._before, self._max_step, strict=True
            )
        ]
        self._write()

    def _write(self) -> None:
        yaw = float(self._sim.data.qpos[self._yaw_adr])
        c, s = math.cos(yaw), math.sin(yaw)
        vx, vy, wz = self._applied
        ctrl = self._sim.data.ctrl
        ctrl[self._ctrl[0]] = c * vx - s * vy
        ctrl[self._ctrl[1]] = s * vx + c * vy
        ctrl[self._ctrl[2]] = wz


class JointDriver:
    """Arm and head joints: velocity commands, or position commands followed."""

    def __init__(self, sim: Sim, robot: RobotSpec) -> None:
        self._sim = sim
        self._period = robot.driver_period_s
        ix = sim.index
        self._ctrl = {j: ix.actuator_id(j) for j in COMMANDABLE_JOINTS}
        self._act = {
            j: int(sim.model.actuator_actadr[self._ctrl[j]]) for j in COMMANDABLE_JOINTS
        }
        self._vmax = {j: robot.servos[j].max_velocity for j in COMMANDABLE_JOINTS}
        self._amax = {j: robot.servos[j].max_acceleration for j in COMMANDABLE_JOINTS}
        self._range = {j: ix.joint_range(j) for j in COMMANDABLE_JOINTS}
        self._servo = {
            j: (self._ctrl[j], self._act[j], self._vmax[j], self._amax[j])
            for j in COMMANDABLE_JOINTS
        }
        self.reset()

    def reset(self) -> None:
        """Hold every joint where it is."""
        self._velocity: dict[str, float] = dict.fromkeys(COMMANDABLE_JOINTS, 0.0)
        self._position: dict[str, float] = {}
        self._rate_before: dict[str, float] = dict.fromkeys(COMMANDABLE_JOINTS, 0.0)
        self._tick_step = -1
        for j in COMMANDABLE_JOINTS:
            self._sim.data.ctrl[self._ctrl[j]] = 0.0

    def _check(self, names: Mapping[str, float]) -> None:
        for name in names:
            if name not in self._ctrl:
                raise UnknownNameError("commandable joint", name, COMMANDABLE_JOINTS)

    def command_velocities(self, velocities: Mapping[str, float]) -> None:
        """Velocity commands [m/s or rad/s], clipped to each joint's limit."""
        if not velocities.keys() <= self._ctrl.keys():
            self._check(velocities)  # raises, naming the valid joints
        ctrl, position = self._sim.data.ctrl, self._position
        for name, v in velocities.items():
            vmax = self._vmax[name]
            value = _clip(float(v), -vmax, vmax)
            self._velocity[name] = value
            if position:
                position.pop(name, None)
            ctrl[self._ctrl[name]] = value

    def command_positions(self, positions: Mapping[str, float]) -> None:
        """Position targets [m or rad], within each joint's speed and acceleration.

        Each joint follows a trapezoidal profile, re-planned every period.
        """
        self._check(positions)
        ctrl = self._sim.data.ctrl
        for name, q in positions.items():
            low, high = self._range[name]
            if name not in self._position:  # entering position mode: ramp from here
                self._rate_before[name] = float(ctrl[self._ctrl[name]])
            self._position[name] = _clip(float(q), low, high)
        if self._sim.step_index == self._tick_step:
            self._follow()

    def position_targets(self) -> dict[str, float]:
        """Joints in position mode and their targets."""
        return dict(self._position)

    def tick(self) -> None:
        """Update the rates of joints in position mode."""
        self._tick_step = self._sim.step_index
        if not self._position:
            return
        ctrl = self._sim.data.ctrl
        for name in self._position:
            self._rate_before[name] = float(ctrl[self._ctrl[name]])
        self._follow()

    def _follow(self) -> None:
        act, ctrl, period = self._sim.data.act, self._sim.data.ctrl, self._period
        for name, target in self._position.items():
            c, a, vmax, amax = self._servo[name]
            error = target - act[a]
            # Fastest rate that can still stop at the target, and lands on it.
            distance = abs(error)
            stop = min(vmax, math.sqrt(2.0 * amax * distance), distance / period)
            before = self._rate_before[name]
            dv = amax * period
            rate = stop if error >= 0.0 else -stop
            ctrl[c] = _clip(rate, before - dv, before + dv)


class GripperDriver:
    """``hand_motor_joint``: follow a width, or hold a grip force (effort mode)."""

    def __init__(self, sim: Sim, robot: RobotSpec) -> None:
        self._sim = sim
        self._spec = robot.gripper
        self._robot = robot
        self._period = robot.driver_period_s
        ix = sim.index
        self._ctrl = ix.actuator_id(GRIPPER_JOINT)
        self._qadr = ix.qpos_adr(GRIPPER_JOINT)
        self._low, self._high = ix.joint_range(GRIPPER_JOINT)
        self.reset()

    def reset(self) -> None:
        """Hold the current opening."""
        self._goal = float(self._sim.data.ctrl[self._ctrl])
        self._before = self._goal
        self._effort_N: float | None = None
        self._tick_step = -1

    @property
    def effort_N(self) -> float | None:
        """The grip force held per finger [N], or ``None`` in position mode."""
        return self._effort_N

    def command_width(self, width_m: float) -> None:
        """Open or close to ``width_m`` between the fingertips [m]."""
        angle = self._robot.gripper.angle_for_width(width_m)
        self._goal = _clip(angle, self._low, self._high)
        if self._effort_N is not None:  # leaving effort mode: ramp from the fingers
            self._before = float(self._sim.data.qpos[self._qadr])
            self._sim.data.ctrl[self._ctrl] = self._before
        self._effort_N = None
        if self._sim.step_index == self._tick_step:
            self._apply()

    def command_effort(self, effort_N: float) -> None:
        """Close and hold a grip force of ``effort_N`` per finger [N] (>= 0)."""
        self._effort_N = max(0.0, float(effort_N))
        if self._sim.step_index == self._tick_step:
            self._apply()

    def grip_torque_Nm(self, effort_N: float) -> float:
        """Motor torque for a per-finger force [N m], within the torque limit.

        The pads translate on arcs of radius ``L`` (parallelogram fingers), so by
        virtual work ``tau = 2 L cos(q) F``.
        """
        q = float(self._sim.data.qpos[self._qadr])
        tau = 2.0 * self._spec.proximal_length_m * math.cos(q) * effort_N
        return min(tau, self._spec.max_torque_Nm)

    def tick(self) -> None:
        """Advance the position ramp or refresh the effort set point."""
        self._tick_step = self._sim.step_index
        self._before = float(self._sim.data.ctrl[self._ctrl])
        self._apply()

    def _apply(self) -> None:
        ctrl = self._sim.data.ctrl
        if self._effort_N is not None:
            q = float(self._sim.data.qpos[self._qadr])
            offset = self.grip_torque_Nm(self._effort_N) / self._spec.kp_Nm_per_rad
            ctrl[self._ctrl] = _clip(q - offset, self._low, self._high)
            return
        step = self._spec.max_velocity_radps * self._period
        ctrl[self._ctrl] = self._before + _clip(self._goal - self._before, -step, step)


class FollowingErrorLimit:
    """Anti-windup for the velocity servos: the set point stays near the joint.

    A velocity servo integrates its command into a set point. If the joint is
    blocked (the base against a table), an unbounded set point would run ahead and
    keep pushing after the command is reversed. Each period the set point is pulled
    back to within ``FOLLOWING_ERROR_FACTOR`` times the servo's lag at full speed
    (``kv * max_velocity / kp``) of the joint, as a real drive's following-error
    limit does.
    """

    #: Allowed following error as a multiple of the full-speed lag.
    FOLLOWING_ERROR_FACTOR = 2.0

    def __init__(self, sim: Sim, robot: RobotSpec) -> None:
        self._sim = sim
        ix = sim.index
        names = (*BASE_JOINTS, *COMMANDABLE_JOINTS)
        self._servos = [
            (
                int(sim.model.actuator_actadr[ix.actuator_id(j)]),
                ix.qpos_adr(j),
                self.FOLLOWING_ERROR_FACTOR
                * robot.servos[j].kv
                * robot.servos[j].max_velocity
                / robot.servos[j].kp,
            )
            for j in names
        ]
        self._act_at = np.array([a for a, _, _ in self._servos], dtype=np.int64)
        self._qpos_at = np.array([p for _, p, _ in self._servos], dtype=np.int64)
        self._limits = np.array([lim for _, _, lim in self._servos])
        # Imported here: numba takes a while to import, and only a process that
        # runs the simulated robot needs it.
        from world.robot._driver_kernel import clamp_set_points

        self._clamp = clamp_set_points

    def tick(self) -> None:
        """Clamp every set point to its following-error band.

        One compiled call (``world.robot._driver_kernel``): the same comparisons and
        sums as :meth:`tick_reference`, bit for bit, without a Python loop over the
        ten servos every period.
        """
        data = self._sim.data
        self._clamp(data.act, data.qpos, self._act_at, self._qpos_at, self._limits)

    def tick_reference(self) -> None:
        """:meth:`tick` in plain Python (what the tests compare it with)."""
        act, qpos = self._sim.data.act, self._sim.data.qpos
        for a, p, limit in self._servos:
            q = qpos[p]
            error = act[a] - q
            if error > limit:
                act[a] = q + limit
            elif error < -limit:
                act[a] = q - limit

    def sync(self) -> None:
        """Set every set point to its joint's position (hold where it is)."""
        act, qpos = self._sim.data.act, self._sim.data.qpos
        for a, p, _ in self._servos:
            act[a] = qpos[p]


class HSRDrivers:
    """The controller that ticks the drivers at the robot's driver period."""

    def __init__(
        self,
        base: BaseDriver,
        joints: JointDriver,
        gripper: GripperDriver,
        limit: FollowingErrorLimit,
        period_s: float,
    ) -> None:
        self.base = base
        self.joints = joints
        self.gripper = gripper
        self.limit = limit
        self._period_s = period_s

    @property
    def period_s(self) -> float:
        """Driver period [s]."""
        return self._period_s

    def update(self, time_s: float) -> None:
        """Tick every driver (``time_s`` is unused: the drivers read the sim)."""
        del time_s
        self.limit.tick()
        self.base.tick()
        self.joints.tick()
        self.gripper.tick()

    def hold(self) -> None:
        """Stop now: base velocity zero at once, every servo holds where it is."""
        self.base.stop_now()
        self.joints.reset()
        self.limit.sync()

    def reset(self) -> None:
        """Clear all commands (after a Sim reset)."""
        self.base.reset()
        self.joints.reset()
        self.gripper.reset()
