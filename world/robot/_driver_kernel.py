"""The drivers' per-period arithmetic, compiled (``world.robot.drivers``).

Each function is the formula of one driver written over arrays of its state, with
the same comparisons, sums and products in the same order as the plain Python it
replaced (IEEE doubles either way, and the same C library's ``sqrt`` and ``cos``,
so the same bits: ``tests/world/test_driver_kernel.py`` runs both side by side).
:func:`tick` is one period of all the drivers in one call.

The first call in a process compiles them or loads them from numba's cache
(``cache=True``: ``__pycache__`` beside this file).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = (
    "BASE_APPLIED",
    "BASE_BEFORE",
    "BASE_TARGET",
    "GRIPPER_BEFORE",
    "GRIPPER_EFFORT",
    "GRIPPER_GOAL",
    "base_command",
    "base_ramp",
    "base_write",
    "clamp_set_points",
    "grip_torque",
    "gripper_apply",
    "joint_velocities",
    "joints_follow",
    "tick",
)

#: Rows of the base driver's state, (3, 3): the clipped command, the velocity
#: applied this period and the one applied the period before (vx, vy, wz each).
BASE_TARGET, BASE_APPLIED, BASE_BEFORE = 0, 1, 2
#: Entries of the gripper driver's state, (3,): the motor angle to follow, the set
#: point of the period before, and the grip force held (NaN in position mode).
GRIPPER_GOAL, GRIPPER_BEFORE, GRIPPER_EFFORT = 0, 1, 2


@njit(cache=True)
def _clip(value: float, low: float, high: float) -> float:
    return low if value < low else high if value > high else value


@njit(cache=True)
def clamp_set_points(
    act: np.ndarray,
    qpos: np.ndarray,
    act_at: np.ndarray,
    qpos_at: np.ndarray,
    limits: np.ndarray,
) -> None:
    """Pull set point ``act[act_at[i]]`` within ``limits[i]`` of its joint's position.

    The following-error limit of ``FollowingErrorLimit.tick``.
    """
    for i in range(act_at.shape[0]):
        a = act_at[i]
        q = qpos[qpos_at[i]]
        limit = limits[i]
        error = act[a] - q
        if error > limit:
            act[a] = q + limit
        elif error < -limit:
            act[a] = q - limit


@njit(cache=True)
def base_command(
    state: np.ndarray, max_speed: np.ndarray, vx: float, vy: float, wz: float
) -> None:
    """Set the base's command, each component clipped to its speed limit."""
    state[BASE_TARGET, 0] = _clip(vx, -max_speed[0], max_speed[0])
    state[BASE_TARGET, 1] = _clip(vy, -max_speed[1], max_speed[1])
    state[BASE_TARGET, 2] = _clip(wz, -max_speed[2], max_speed[2])


@njit(cache=True)
def base_ramp(  # noqa: PLR0917 - numba takes positional arguments
    state: np.ndarray,
    max_step: np.ndarray,
    ctrl: np.ndarray,
    ctrl_at: np.ndarray,
    qpos: np.ndarray,
    yaw_adr: int,
    new_period: bool,
) -> None:
    """Ramp the applied velocity towards the command; write the servo rates.

    Args:
        state: the base's state (rows :data:`BASE_TARGET`, ...), updated.
        max_step: the largest change in one period (vx, vy, wz).
        ctrl: MuJoCo's controls, written at ``ctrl_at`` (x, y, yaw servos).
        ctrl_at: the base servos' actuators.
        qpos: MuJoCo's positions (the heading at ``yaw_adr``).
        yaw_adr: the heading's address.
        new_period: a new period starts: ramp from the velocity applied in the
            last one (else this period's ramp is redone for a new command).
    """
    if new_period:
        for k in range(3):
            state[BASE_BEFORE, k] = state[BASE_APPLIED, k]
    for k in range(3):
        b = state[BASE_BEFORE, k]
        state[BASE_APPLIED, k] = b + _clip(
            state[BASE_TARGET, k] - b, -max_step[k], max_step[k]
        )
    base_write(state, ctrl, ctrl_at, qpos, yaw_adr)


@njit(cache=True)
def base_write(
    state: np.ndarray,
    ctrl: np.ndarray,
    ctrl_at: np.ndarray,
    qpos: np.ndarray,
    yaw_adr: int,
) -> None:
    """The applied base-frame velocity as odometry-frame servo rates."""
    yaw = qpos[yaw_adr]
    c, s = math.cos(yaw), math.sin(yaw)
    vx, vy, wz = state[BASE_APPLIED, 0], state[BASE_APPLIED, 1], state[BASE_APPLIED, 2]
    ctrl[ctrl_at[0]] = c * vx - s * vy
    ctrl[ctrl_at[1]] = s * vx + c * vy
    ctrl[ctrl_at[2]] = wz


@njit(cache=True)
def joint_velocities(  # noqa: PLR0917 - numba takes positional arguments
    values: np.ndarray,
    first: int,
    position_mode: np.ndarray,
    vmax: np.ndarray,
    ctrl: np.ndarray,
    ctrl_at: np.ndarray,
) -> None:
    """Velocity commands for joints ``first, first + 1, ...``, clipped to the limits.

    Each leaves position mode; its servo gets the clipped velocity at once.
    """
    for i in range(values.shape[0]):
        k = first + i
        value = _clip(values[i], -vmax[k], vmax[k])
        position_mode[k] = False
        ctrl[ctrl_at[k]] = value


@njit(cache=True)
def joints_follow(  # noqa: PLR0917 - numba takes positional arguments
    position_mode: np.ndarray,
    target: np.ndarray,
    rate_before: np.ndarray,
    ctrl: np.ndarray,
    ctrl_at: np.ndarray,
    act: np.ndarray,
    act_at: np.ndarray,
    vmax: np.ndarray,
    amax: np.ndarray,
    period: float,
    new_period: bool,
) -> None:
    """The rates of the joints in position mode, each on its trapezoidal profile.

    The fastest rate that can still stop at the target and lands on it, within
    the acceleration from the rate of the period before.
    """
    for k in range(position_mode.shape[0]):
        if not position_mode[k]:
            continue
        c = ctrl_at[k]
        if new_period:
            rate_before[k] = ctrl[c]
        error = target[k] - act[act_at[k]]
        distance = abs(error)
        # min(vmax, sqrt(...), distance / period) as Python's min picks it.
        stop = vmax[k]
        braking = math.sqrt(2.0 * amax[k] * distance)
        if braking < stop:  # noqa: PLR1730 - min() as Python's picks, written out
            stop = braking
        landing = distance / period
        if landing < stop:  # noqa: PLR1730
            stop = landing
        before = rate_before[k]
        dv = amax[k] * period
        rate = stop if error >= 0.0 else -stop
        ctrl[c] = _clip(rate, before - dv, before + dv)


@njit(cache=True)
def grip_torque(
    q: float, effort: float, proximal_length: float, max_torque: float
) -> float:
    """The motor torque for a per-finger force, within the torque limit [N m]."""
    tau = 2.0 * proximal_length * math.cos(q) * effort
    return max_torque if max_torque < tau else tau


@njit(cache=True)
def gripper_apply(  # noqa: PLR0917 - numba takes positional arguments
    state: np.ndarray,
    ctrl: np.ndarray,
    ctrl_adr: int,
    qpos: np.ndarray,
    qpos_adr: int,
    params: np.ndarray,
    new_period: bool,
) -> None:
    """The gripper's set point: a held grip force, or a step towards the width.

    Args:
        state: the gripper's state (:data:`GRIPPER_GOAL`, ...), updated.
        ctrl: MuJoCo's controls, written at ``ctrl_adr``.
        ctrl_adr: the gripper motor's actuator.
        qpos: MuJoCo's positions (the motor angle at ``qpos_adr``).
        qpos_adr: the motor angle's address.
        params: proximal length [m], torque limit [N m], servo gain [N m/rad],
            angle range low and high [rad], largest step per period [rad].
        new_period: a new period starts: step from the present set point.
    """
    if new_period:
        state[GRIPPER_BEFORE] = ctrl[ctrl_adr]
    effort = state[GRIPPER_EFFORT]
    low, high = params[3], params[4]
    if not math.isnan(effort):
        q = qpos[qpos_adr]
        offset = grip_torque(q, effort, params[0], params[1]) / params[2]
        ctrl[ctrl_adr] = _clip(q - offset, low, high)
        return
    step = params[5]
    before = state[GRIPPER_BEFORE]
    ctrl[ctrl_adr] = before + _clip(state[GRIPPER_GOAL] - before, -step, step)


@njit(cache=True)
def tick(  # noqa: PLR0917 - numba takes positional arguments
    ctrl: np.ndarray,
    act: np.ndarray,
    qpos: np.ndarray,
    limit_act_at: np.ndarray,
    limit_qpos_at: np.ndarray,
    limits: np.ndarray,
    base_state: np.ndarray,
    base_max_step: np.ndarray,
    base_ctrl_at: np.ndarray,
    yaw_adr: int,
    position_mode: np.ndarray,
    joint_target: np.ndarray,
    rate_before: np.ndarray,
    joint_ctrl_at: np.ndarray,
    joint_act_at: np.ndarray,
    vmax: np.ndarray,
    amax: np.ndarray,
    period: float,
    gripper_state: np.ndarray,
    gripper_ctrl: int,
    gripper_qpos: int,
    gripper_params: np.ndarray,
) -> None:
    """One period of every driver, in the order ``HSRDrivers.update`` runs them.

    The following-error limit, the base's ramp, the joints' position profiles and
    the gripper's set point.
    """
    clamp_set_points(act, qpos, limit_act_at, limit_qpos_at, limits)
    base_ramp(base_state, base_max_step, ctrl, base_ctrl_at, qpos, yaw_adr, True)
    joints_follow(
        position_mode,
        joint_target,
        rate_before,
        ctrl,
        joint_ctrl_at,
        act,
        joint_act_at,
        vmax,
        amax,
        period,
        True,
    )
    gripper_apply(
        gripper_state, ctrl, gripper_ctrl, qpos, gripper_qpos, gripper_params, True
    )
