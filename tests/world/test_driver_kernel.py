"""The compiled drivers give the same bits as the plain Python they replaced.

The reference below is the drivers' code before it was compiled
(``world.robot._driver_kernel``), word for word. Two Sims of the same scene run
side by side from the same reset, one with the robot's drivers and one with the
reference, under the same scripted commands (base velocities, arm and head
velocities and positions, gripper widths and grip forces; some issued between
periods, some at the instant of a tick by a controller after the drivers): their
controls, set points and states must be equal bit for bit after every period.
"""

from __future__ import annotations

import math
import typing
from collections.abc import Mapping

import numpy as np
import pytest
from numpy.typing import NDArray

from world import HSR, Sim, UnknownNameError
from world.robot.drivers import COMMANDABLE_JOINTS, HSRDrivers
from world.robot.names import ARM_JOINTS, BASE_JOINTS, GRIPPER_JOINT, HEAD_JOINTS


# --------------------------------------------------- the reference (before)
def _clip(value: float, low: float, high: float) -> float:
    return low if value < low else high if value > high else value


class _ReferenceBaseDriver:
    """Holonomic base: base-frame velocity in, odometry-frame servo rates out."""

    def __init__(self, sim: Sim, robot: typing.Any) -> None:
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


class _ReferenceJointDriver:
    """Arm and head joints: velocity commands, or position commands followed."""

    def __init__(self, sim: Sim, robot: typing.Any) -> None:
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


class _ReferenceGripperDriver:
    """``hand_motor_joint``: follow a width, or hold a grip force (effort mode)."""

    def __init__(self, sim: Sim, robot: typing.Any) -> None:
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


class _ReferenceDrivers:
    """``HSRDrivers.update`` as it was: the limit, then each driver's tick."""

    def __init__(self, sim: Sim, drivers: HSRDrivers) -> None:
        robot = sim.scene.robot
        self.base = _ReferenceBaseDriver(sim, robot)
        self.joints = _ReferenceJointDriver(sim, robot)
        self.gripper = _ReferenceGripperDriver(sim, robot)
        self.limit = drivers.limit  # its compiled clamp has its own test
        self.period_s = drivers.period_s

    def update(self, time_s: float) -> None:
        del time_s
        self.limit.tick()
        self.base.tick()
        self.joints.tick()
        self.gripper.tick()


# ------------------------------------------------------------- the script
#: (period, what): commands issued before that period's tick ("between") or by a
#: controller right after the drivers' tick ("at the tick").
_HEAD_AND_ARM = (*ARM_JOINTS, *HEAD_JOINTS)


def _script(rng: np.random.Generator, periods: int) -> list[tuple[str, tuple]]:
    """A random mix of every command, one or none per period."""
    kinds = ("base", "velocities", "arm", "positions", "width", "effort", "none")
    script: list[tuple[str, tuple]] = []
    for _ in range(periods):
        kind = kinds[int(rng.integers(len(kinds)))]
        if kind == "base":
            script.append((kind, tuple(rng.normal(0.0, 0.4, 3).tolist())))
        elif kind == "velocities":
            names = rng.choice(
                _HEAD_AND_ARM, size=int(rng.integers(1, 4)), replace=False
            )
            script.append(
                (kind, tuple((str(n), float(rng.normal(0.0, 0.6))) for n in names))
            )
        elif kind == "arm":
            script.append((kind, tuple(rng.normal(0.0, 0.6, len(ARM_JOINTS)).tolist())))
        elif kind == "positions":
            names = rng.choice(
                _HEAD_AND_ARM, size=int(rng.integers(1, 4)), replace=False
            )
            script.append(
                (kind, tuple((str(n), float(rng.uniform(-1.5, 1.5))) for n in names))
            )
        elif kind == "width":
            script.append((kind, (float(rng.uniform(0.0, 0.14)),)))
        elif kind == "effort":
            script.append((kind, (float(rng.uniform(-1.0, 15.0)),)))
        else:
            script.append((kind, ()))
    return script


def _issue(drivers: typing.Any, kind: str, values: tuple, compiled: bool) -> None:
    if kind == "base":
        drivers.base.command(*values)
    elif kind == "velocities":
        drivers.joints.command_velocities(dict(values))
    elif kind == "arm":
        if compiled:
            drivers.joints.command_arm_velocities(np.array(values))
        else:
            drivers.joints.command_velocities(
                dict(zip(ARM_JOINTS, values, strict=True))
            )
    elif kind == "positions":
        drivers.joints.command_positions(dict(values))
    elif kind == "width":
        drivers.gripper.command_width(*values)
    elif kind == "effort":
        drivers.gripper.command_effort(*values)


class _AtTheTick:
    """A controller after the drivers: issues this period's command at the tick."""

    def __init__(self, drivers: typing.Any, compiled: bool, period_s: float) -> None:
        self.drivers, self.compiled, self.period_s = drivers, compiled, period_s
        self.pending: tuple[str, tuple] | None = None

    def update(self, time_s: float) -> None:
        del time_s
        if self.pending is not None:
            _issue(self.drivers, *self.pending, self.compiled)
            self.pending = None


def _rig(compiled: bool) -> tuple[Sim, typing.Any, _AtTheTick]:
    sim = Sim.load("dining_table", "salt_box")
    hsr = HSR(sim)
    drivers: typing.Any = hsr._drivers
    if not compiled:
        sim.remove_controller(hsr._drivers)
        drivers = _ReferenceDrivers(sim, hsr._drivers)
        sim.add_controller(drivers)
    at_tick = _AtTheTick(drivers, compiled, drivers.period_s)
    sim.add_controller(at_tick)
    sim.reset(3)
    if not compiled:  # the reset hooks reset the robot's own drivers
        for driver in (drivers.base, drivers.joints, drivers.gripper):
            driver.reset()
    return sim, drivers, at_tick


@pytest.mark.parametrize("seed", [1, 2])
def test_the_compiled_drivers_write_the_bits_the_python_drivers_did(seed: int) -> None:
    rng = np.random.default_rng(seed)
    script = _script(rng, 300)
    at_tick_instant = rng.random(len(script)) < 0.5
    rigs = [_rig(compiled=True), _rig(compiled=False)]
    steps = rigs[0][0].steps_for(rigs[0][1].period_s)
    moved = 0.0
    for (kind, values), at_tick in zip(script, at_tick_instant, strict=True):
        for sim, drivers, controller in rigs:
            compiled = controller.compiled
            if at_tick:
                controller.pending = (kind, values)
            else:
                _issue(drivers, kind, values, compiled)
            sim.step(steps)
        (a, _, _), (b, _, _) = rigs
        for name in ("ctrl", "act", "qpos", "qvel"):
            assert np.array_equal(getattr(a.data, name), getattr(b.data, name)), name
        moved = max(moved, float(np.max(np.abs(a.data.ctrl))))
    # The script did drive the robot (the comparison is not of two idle robots).
    assert moved > 0.1
    compiled_drivers, reference = rigs[0][1], rigs[1][1]
    assert compiled_drivers.base.target.tolist() == reference.base.target.tolist()
    assert compiled_drivers.gripper.effort_N == reference.gripper.effort_N
    assert (
        compiled_drivers.joints.position_targets()
        == reference.joints.position_targets()
    )


def test_arm_velocities_by_array_take_the_arm_joints_only() -> None:
    sim = Sim.load("dining_table", "salt_box")
    hsr = HSR(sim)
    sim.reset(0)
    with pytest.raises(ValueError, match="one per joint of arm_lift_joint"):
        hsr.command_arm_velocities(np.zeros(len(COMMANDABLE_JOINTS)))
    with pytest.raises(UnknownNameError, match="commandable joint"):
        hsr.command_joint_velocities({GRIPPER_JOINT: 0.1})
    assert set(BASE_JOINTS).isdisjoint(COMMANDABLE_JOINTS)


def test_the_drivers_state_layout_is_the_kernels() -> None:
    from world.robot import _driver_kernel as kernel
    from world.robot import drivers

    assert (drivers.BASE_TARGET, drivers.BASE_APPLIED) == (
        kernel.BASE_TARGET,
        kernel.BASE_APPLIED,
    )
    assert (drivers.GRIPPER_GOAL, drivers.GRIPPER_BEFORE, drivers.GRIPPER_EFFORT) == (
        kernel.GRIPPER_GOAL,
        kernel.GRIPPER_BEFORE,
        kernel.GRIPPER_EFFORT,
    )
