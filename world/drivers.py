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

import numpy as np

from world.errors import UnknownNameError
from world.names import ARM_JOINTS, BASE_JOINTS, GRIPPER_JOINT, HEAD_JOINTS
from world.robot_spec import RobotSpec
from world.sim import Sim, gripper_angle_for_width

__all__ = ("BaseDriver", "GripperDriver", "HSRDrivers", "JointDriver")

#: Joints that take joint commands (the base takes base-frame velocities instead).
COMMANDABLE_JOINTS: tuple[str, ...] = (*ARM_JOINTS, *HEAD_JOINTS)


class BaseDriver:
    """Holonomic base: base-frame velocity in, odometry-frame servo rates out."""

    def __init__(self, sim: Sim, robot: RobotSpec) -> None:
        self._sim = sim
        self._limits = robot.base
        self._period = robot.driver_period_s
        ix = sim.index
        self._ctrl = [ix.actuator_id(j) for j in BASE_JOINTS]
        self._yaw_adr = ix.qpos_adr(BASE_JOINTS[2])
        self.reset()

    def reset(self) -> None:
        """Stop: zero command and zero applied velocity."""
        self._target = np.zeros(3)
        self._applied = np.zeros(3)
        self._before = np.zeros(3)
        self._tick_step = -1
        self._write()

    @property
    def target(self) -> np.ndarray:
        """Commanded (vx [m/s], vy [m/s], wz [rad/s]) in the base frame, clipped."""
        return self._target.copy()

    @property
    def applied(self) -> np.ndarray:
        """Velocity applied this period after the acceleration ramp (base frame)."""
        return self._applied.copy()

    def command(self, vx_mps: float, vy_mps: float, wz_radps: float) -> None:
        """Set the base-frame velocity command (clipped to the speed limits)."""
        lin, ang = (
            self._limits.max_linear_speed_mps,
            self._limits.max_angular_speed_radps,
        )
        self._target = np.array(
            [
                float(np.clip(vx_mps, -lin, lin)),
                float(np.clip(vy_mps, -lin, lin)),
                float(np.clip(wz_radps, -ang, ang)),
            ]
        )
        if self._sim.step_index == self._tick_step:
            self._ramp()  # same instant as the tick: redo this period's ramp

    def tick(self) -> None:
        """Start a new period: ramp from the last period's velocity."""
        self._before = self._applied.copy()
        self._tick_step = self._sim.step_index
        self._ramp()

    def _ramp(self) -> None:
        lin = self._limits.max_linear_acceleration_mps2 * self._period
        ang = self._limits.max_angular_acceleration_radps2 * self._period
        step = np.clip(self._target - self._before, [-lin, -lin, -ang], [lin, lin, ang])
        self._applied = self._before + step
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
        self._check(velocities)
        for name, v in velocities.items():
            vmax = self._vmax[name]
            self._velocity[name] = float(np.clip(v, -vmax, vmax))
            self._position.pop(name, None)
            self._sim.data.ctrl[self._ctrl[name]] = self._velocity[name]

    def command_positions(self, positions: Mapping[str, float]) -> None:
        """Position targets [m or rad], within each joint's speed and acceleration.

        Each joint follows a trapezoidal profile, re-planned every period.
        """
        self._check(positions)
        for name, q in positions.items():
            low, high = self._sim.index.joint_range(name)
            self._position[name] = float(np.clip(q, low, high))
        if self._sim.step_index == self._tick_step:
            self._follow()

    def position_targets(self) -> dict[str, float]:
        """Joints in position mode and their targets."""
        return dict(self._position)

    def tick(self) -> None:
        """Update the rates of joints in position mode."""
        self._tick_step = self._sim.step_index
        ctrl = self._sim.data.ctrl
        for name in COMMANDABLE_JOINTS:
            self._rate_before[name] = float(ctrl[self._ctrl[name]])
        self._follow()

    def _follow(self) -> None:
        act, ctrl, period = self._sim.data.act, self._sim.data.ctrl, self._period
        for name, target in self._position.items():
            vmax, amax = self._vmax[name], self._amax[name]
            error = target - float(act[self._act[name]])
            # Fastest rate that can still stop at the target, and lands on it.
            stop = min(vmax, math.sqrt(2.0 * amax * abs(error)), abs(error) / period)
            before = self._rate_before[name]
            rate = float(
                np.clip(
                    math.copysign(stop, error),
                    before - amax * period,
                    before + amax * period,
                )
            )
            ctrl[self._ctrl[name]] = rate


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
        angle = gripper_angle_for_width(self._robot, width_m)
        self._goal = float(np.clip(angle, self._low, self._high))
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
            ctrl[self._ctrl] = float(np.clip(q - offset, self._low, self._high))
            return
        step = self._spec.max_velocity_radps * self._period
        ctrl[self._ctrl] = self._before + float(
            np.clip(self._goal - self._before, -step, step)
        )


class HSRDrivers:
    """The controller that ticks the three drivers at the robot's driver period."""

    def __init__(
        self,
        base: BaseDriver,
        joints: JointDriver,
        gripper: GripperDriver,
        period_s: float,
    ) -> None:
        self.base = base
        self.joints = joints
        self.gripper = gripper
        self._period_s = period_s

    @property
    def period_s(self) -> float:
        """Driver period [s]."""
        return self._period_s

    def update(self, time_s: float) -> None:
        """Tick every driver (``time_s`` is unused: the drivers read the sim)."""
        del time_s
        self.base.tick()
        self.joints.tick()
        self.gripper.tick()

    def reset(self) -> None:
        """Clear all commands (after a Sim reset)."""
        self.base.reset()
        self.joints.reset()
        self.gripper.reset()
