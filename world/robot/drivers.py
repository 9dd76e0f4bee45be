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


#: The rows of the base's state and the entries of the gripper's, as
#: ``world.robot._driver_kernel`` lays them out (not imported from it here: numba
#: takes a while to import, and only a process that runs the robot needs it).
BASE_TARGET, BASE_APPLIED = 0, 1
GRIPPER_GOAL, GRIPPER_BEFORE, GRIPPER_EFFORT = 0, 1, 2


def _clip(value: float, low: float, high: float) -> float:
    return low if value < low else high if value > high else value


class BaseDriver:
    """Holonomic base: base-frame velocity in, odometry-frame servo rates out."""

    def __init__(self, sim: Sim, robot: RobotSpec) -> None:
        # Imported here: numba takes a while to import, and only a process that
        # runs the simulated robot needs it.
        from world.robot import _driver_kernel as kernel

        self._sim = sim
        data = sim.data  # the same MjData, and so the same arrays, for the Sim's life
        self._ctrl_array, self._qpos_array = data.ctrl, data.qpos
        limits = robot.base
        self._max_speed = np.array(
            [
                limits.max_linear_speed_mps,
                limits.max_linear_speed_mps,
                limits.max_angular_speed_radps,
            ]
        )
        period = robot.driver_period_s
        self._max_step = np.array(
            [
                limits.max_linear_acceleration_mps2 * period,
                limits.max_linear_acceleration_mps2 * period,
                limits.max_angular_acceleration_radps2 * period,
            ]
        )
        ix = sim.index
        self._ctrl = np.array([ix.actuator_id(j) for j in BASE_JOINTS], dtype=np.intp)
        self._yaw_adr = ix.qpos_adr(BASE_JOINTS[2])
        # Rows: the clipped command, the velocity applied this period, the one
        # applied the period before (``_driver_kernel.BASE_TARGET``, ...).
        self._state = np.zeros((3, 3))
        self._command_kernel = kernel.base_command
        self._ramp_kernel = kernel.base_ramp
        self._write_kernel = kernel.base_write
        self.reset()

    def stop_now(self) -> None:
        """Zero command and zero applied velocity, without the deceleration ramp."""
        self.reset()

    def reset(self) -> None:
        """Stop: zero command and zero applied velocity."""
        self._state[:] = 0.0
        self._tick_step = -1
        self._write_kernel(
            self._state, self._ctrl_array, self._ctrl, self._qpos_array, self._yaw_adr
        )

    @property
    def target(self) -> NDArray[np.float64]:
        """Commanded (vx [m/s], vy [m/s], wz [rad/s]) in the base frame, clipped."""
        target: NDArray[np.float64] = self._state[BASE_TARGET].copy()
        return target

    @property
    def applied(self) -> NDArray[np.float64]:
        """Velocity applied this period after the acceleration ramp (base frame)."""
        applied: NDArray[np.float64] = self._state[BASE_APPLIED].copy()
        return applied

    def command(self, vx_mps: float, vy_mps: float, wz_radps: float) -> None:
        """Set the base-frame velocity command (clipped to the speed limits)."""
        self._command_kernel(
            self._state, self._max_speed, float(vx_mps), float(vy_mps), float(wz_radps)
        )
        if self._sim.step_index == self._tick_step:
            self._redo_period()  # same instant as the tick: redo the ramp

    def _redo_period(self) -> None:
        """This period's part again, after a command at the tick's instant.

        The period itself starts in ``HSRDrivers.update`` (one compiled call).
        """
        self._ramp_kernel(
            self._state,
            self._max_step,
            self._ctrl_array,
            self._ctrl,
            self._qpos_array,
            self._yaw_adr,
            False,  # not a new period: redo the one that began at this step
        )


class JointDriver:
    """Arm and head joints: velocity commands, or position commands followed.

    The state is kept in arrays over :data:`COMMANDABLE_JOINTS` (the arm's joints
    first), which the compiled per-period arithmetic (``_driver_kernel``) works on.
    """

    def __init__(self, sim: Sim, robot: RobotSpec) -> None:
        from world.robot import _driver_kernel as kernel

        self._sim = sim
        data = sim.data
        self._ctrl_array, self._act_array = data.ctrl, data.act
        self._period = robot.driver_period_s
        ix = sim.index
        names = COMMANDABLE_JOINTS
        self._index = {j: k for k, j in enumerate(names)}
        ctrl = [ix.actuator_id(j) for j in names]
        self._ctrl = np.array(ctrl, dtype=np.intp)
        self._act = np.array(
            [int(sim.model.actuator_actadr[c]) for c in ctrl], dtype=np.intp
        )
        self._vmax = np.array([robot.servos[j].max_velocity for j in names])
        self._amax = np.array([robot.servos[j].max_acceleration for j in names])
        self._range = {j: ix.joint_range(j) for j in names}
        # Python floats and ints for the commands by name (no numpy scalars).
        self._by_name = {
            j: (k, ctrl[k], float(self._vmax[k])) for k, j in enumerate(names)
        }
        self._position_mode = np.zeros(len(names), dtype=np.bool_)
        self._target = np.zeros(len(names))
        self._rate_before = np.zeros(len(names))
        self._velocities_kernel = kernel.joint_velocities
        self._follow_kernel = kernel.joints_follow
        self.reset()

    def reset(self) -> None:
        """Hold every joint where it is."""
        self._position_mode[:] = False
        self._rate_before[:] = 0.0
        self._tick_step = -1
        self._ctrl_array[self._ctrl] = 0.0

    def _check(self, names: Mapping[str, float]) -> None:
        for name in names:
            if name not in self._index:
                raise UnknownNameError("commandable joint", name, COMMANDABLE_JOINTS)

    def command_velocities(self, velocities: Mapping[str, float]) -> None:
        """Velocity commands [m/s or rad/s], clipped to each joint's limit."""
        if not velocities.keys() <= self._index.keys():
            self._check(velocities)  # raises, naming the valid joints
        ctrl, mode, by_name = self._ctrl_array, self._position_mode, self._by_name
        for name, v in velocities.items():
            k, c, vmax = by_name[name]
            mode[k] = False
            ctrl[c] = _clip(float(v), -vmax, vmax)

    def command_arm_velocities(self, velocities: NDArray[np.float64]) -> None:
        """Velocity commands for every arm joint, in the order of ``ARM_JOINTS``.

        What :meth:`command_velocities` does with them by name, in one compiled
        call (the control loop's command every period).

        Args:
            velocities: ``(len(ARM_JOINTS),)`` [m/s or rad/s].
        """
        if velocities.shape != (len(ARM_JOINTS),):
            raise ValueError(
                f"arm velocities have shape {velocities.shape}, not "
                f"({len(ARM_JOINTS)},): one per joint of {', '.join(ARM_JOINTS)}"
            )
        self._velocities_kernel(
            velocities, 0, self._position_mode, self._vmax, self._ctrl_array, self._ctrl
        )

    def command_positions(self, positions: Mapping[str, float]) -> None:
        """Position targets [m or rad], within each joint's speed and acceleration.

        Each joint follows a trapezoidal profile, re-planned every period.
        """
        self._check(positions)
        ctrl, mode = self._ctrl_array, self._position_mode
        for name, q in positions.items():
            k, c, _ = self._by_name[name]
            low, high = self._range[name]
            if not mode[k]:  # entering position mode: ramp from here
                self._rate_before[k] = float(ctrl[c])
                mode[k] = True
            self._target[k] = _clip(float(q), low, high)
        if self._sim.step_index == self._tick_step:
            self._redo_period()

    def position_targets(self) -> dict[str, float]:
        """Joints in position mode and their targets."""
        return {
            j: float(self._target[k])
            for j, k in self._index.items()
            if self._position_mode[k]
        }

    def _redo_period(self) -> None:
        """This period's part again, after a command at the tick's instant.

        The period itself starts in ``HSRDrivers.update`` (one compiled call).
        """
        self._follow_kernel(
            self._position_mode,
            self._target,
            self._rate_before,
            self._ctrl_array,
            self._ctrl,
            self._act_array,
            self._act,
            self._vmax,
            self._amax,
            self._period,
            False,  # not a new period: redo the one that began at this step
        )


class GripperDriver:
    """``hand_motor_joint``: follow a width, or hold a grip force (effort mode)."""

    def __init__(self, sim: Sim, robot: RobotSpec) -> None:
        from world.robot import _driver_kernel as kernel

        self._sim = sim
        data = sim.data
        self._ctrl_array, self._qpos_array = data.ctrl, data.qpos
        self._spec = robot.gripper
        self._robot = robot
        self._period = robot.driver_period_s
        ix = sim.index
        self._ctrl = ix.actuator_id(GRIPPER_JOINT)
        self._qadr = ix.qpos_adr(GRIPPER_JOINT)
        self._low, self._high = ix.joint_range(GRIPPER_JOINT)
        spec = robot.gripper
        self._params = np.array(
            [
                spec.proximal_length_m,
                spec.max_torque_Nm,
                spec.kp_Nm_per_rad,
                self._low,
                self._high,
                spec.max_velocity_radps * self._period,
            ]
        )
        # The angle to follow, the set point of the period before, the grip force
        # held or NaN (``_driver_kernel.GRIPPER_GOAL``, ...).
        self._state = np.zeros(3)
        self._apply_kernel = kernel.gripper_apply
        self._torque_kernel = kernel.grip_torque
        self.reset()

    def reset(self) -> None:
        """Hold the current opening."""
        goal = float(self._ctrl_array[self._ctrl])
        self._state[:] = (goal, goal, math.nan)
        self._tick_step = -1

    @property
    def effort_N(self) -> float | None:
        """The grip force held per finger [N], or ``None`` in position mode."""
        effort = float(self._state[GRIPPER_EFFORT])
        return None if math.isnan(effort) else effort

    def command_width(self, width_m: float) -> None:
        """Open or close to ``width_m`` between the fingertips [m]."""
        angle = self._robot.gripper.angle_for_width(width_m)
        state = self._state
        state[GRIPPER_GOAL] = _clip(angle, self._low, self._high)
        if not math.isnan(state[GRIPPER_EFFORT]):  # leaving effort mode: ramp from
            before = float(self._qpos_array[self._qadr])  # where the fingers are
            state[GRIPPER_BEFORE] = before
            self._ctrl_array[self._ctrl] = before
        state[GRIPPER_EFFORT] = math.nan
        if self._sim.step_index == self._tick_step:
            self._redo_period()

    def command_effort(self, effort_N: float) -> None:
        """Close and hold a grip force of ``effort_N`` per finger [N] (>= 0)."""
        self._state[GRIPPER_EFFORT] = max(0.0, float(effort_N))
        if self._sim.step_index == self._tick_step:
            self._redo_period()

    def grip_torque_Nm(self, effort_N: float) -> float:
        """Motor torque for a per-finger force [N m], within the torque limit.

        The pads translate on arcs of radius ``L`` (parallelogram fingers), so by
        virtual work ``tau = 2 L cos(q) F``.
        """
        q = float(self._qpos_array[self._qadr])
        spec = self._spec
        return float(
            self._torque_kernel(
                q, float(effort_N), spec.proximal_length_m, spec.max_torque_Nm
            )
        )

    def _redo_period(self) -> None:
        """This period's part again, after a command at the tick's instant.

        The period itself starts in ``HSRDrivers.update`` (one compiled call).
        """
        self._apply_kernel(
            self._state,
            self._ctrl_array,
            self._ctrl,
            self._qpos_array,
            self._qadr,
            self._params,
            False,  # not a new period: redo the one that began at this step
        )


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
        from world.robot._driver_kernel import tick

        self.base = base
        self.joints = joints
        self.gripper = gripper
        self.limit = limit
        self._period_s = period_s
        self._sim = base._sim
        self._tick = tick
        # Every array the period's arithmetic works on, fixed for the Sim's life:
        # one compiled call ticks all four drivers.
        self._tick_arguments = (
            base._ctrl_array,
            joints._act_array,
            base._qpos_array,
            limit._act_at,
            limit._qpos_at,
            limit._limits,
            base._state,
            base._max_step,
            base._ctrl,
            base._yaw_adr,
            joints._position_mode,
            joints._target,
            joints._rate_before,
            joints._ctrl,
            joints._act,
            joints._vmax,
            joints._amax,
            joints._period,
            gripper._state,
            gripper._ctrl,
            gripper._qadr,
            gripper._params,
        )

    @property
    def period_s(self) -> float:
        """Driver period [s]."""
        return self._period_s

    def update(self, time_s: float) -> None:
        """Tick every driver (``time_s`` is unused: the drivers read the sim).

        The following-error limit, then the base's ramp, the joints' position
        profiles and the gripper's set point, in one compiled call
        (``_driver_kernel.tick``): the one path a period takes. A command issued
        at the same instant afterwards redoes its own driver's part of the period
        (its ``_redo_period``), which is why each driver remembers the step.
        """
        del time_s
        step = self._sim.step_index
        self.base._tick_step = step
        self.joints._tick_step = step
        self.gripper._tick_step = step
        self._tick(*self._tick_arguments)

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
