"""The safety stop, from what the real HSR senses, and easing off after it.

A real HSR cannot tell the table from the object: it has a six-axis force-torque
sensor in the wrist, bumpers on the base and the efforts of its joints. The
:class:`SafetyMonitor` watches exactly these each control period of a goal:

* the wrist force's change since the goal started (the hand or the fingers
  pressing on something; the start value holds the hand's and a held object's
  weight, so they do not count). The sensor turns with the wrist, and a held
  weight turns in its frame with it: a 0.5 kg salt box read 15 N, and the wrist
  turning 0.55 rad as the hand moved in to place it changed the reading by 8 N
  with nothing touched. So once the change in the sensor's frame passes half
  the limit, it is taken in the arm's base frame instead (the sensor's
  orientation from the joint encoders, :meth:`SafetyMonitor.wrist_change_N`),
  where a held weight stays what it was;
* the servo efforts of the arm lift and the shoulder (``arm_flex_joint``), which
  carry (the arm's weight being compensated by the robot's gravity model) only a
  held object, the arm's own acceleration and whatever the arm pushes on: the
  forearm or the upper arm on the table top, which the wrist sensor, upstream of
  the contact, does not feel;
* the base bumper.

Each has a limit per kind of goal (``wholebody.safety`` in the robot file): a
configuration goal swings the arm fast, and its efforts and wrist forces are
several times those of the slow hand motions, so it has its own, higher limits
(a blocked configuration is also caught by the following error).

After a stop the robot eases off (:class:`EaseOff`): the arm goes back to where it
was a moment before the contact and the base backs off the same way, at low speed,
then both hold. Holding the pose of impact instead leaves the arm pressing on the
table (45-85 N measured) and nothing could recover from there.

The thresholds are calibrated in docs/wholebody.md (normal grasps against table
hits); the referee judges strong collisions independently from MuJoCo's contact
forces (:mod:`world.referee`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Annotated

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from common import SPEC_CONFIG
from world.robot.names import ARM_JOINTS, BASE_JOINTS, FT_SITE

if TYPE_CHECKING:
    from world.robot.hsr import HSR
    from world.robot.kinematics import HSRKinematics

__all__ = ("EaseOff", "SafetyLimits", "SafetyMonitor", "SafetyParams")

PositiveFloat = Annotated[float, Field(gt=0.0, le=1000.0)]

#: The joints whose effort the monitor watches: the lift carries the arm, the
#: shoulder swings it; both feel a push on the forearm or the upper arm.
WATCHED_JOINTS: tuple[str, str] = ("arm_lift_joint", "arm_flex_joint")


@dataclass(frozen=True, slots=True, kw_only=True)
class SafetyLimits:
    """Limits of one kind of goal.

    Attributes:
        wrist_force_N: largest change of the wrist force since the goal started [N].
        lift_effort_N: largest ``arm_lift_joint`` servo effort [N].
        flex_effort_Nm: largest ``arm_flex_joint`` servo effort [N m].
        bumper_force_N: largest force on the base bumper [N].
    """

    __pydantic_config__ = SPEC_CONFIG
    wrist_force_N: PositiveFloat
    lift_effort_N: PositiveFloat
    flex_effort_Nm: PositiveFloat
    bumper_force_N: PositiveFloat


def _moving() -> SafetyLimits:
    # Slow hand motions and base moves: normal grasps measured at most 6.6 N lift,
    # 4.9 N m shoulder, 6.6 N wrist change (with the depth model); table hits at
    # least 28 N, 6.8 N m, 9 N on noise-free depth (docs/wholebody.md, "Safety stop").
    return SafetyLimits(
        wrist_force_N=8.0, lift_effort_N=18.0, flex_effort_Nm=5.0, bumper_force_N=5.0
    )


def _configuration() -> SafetyLimits:
    # Configuration swings: normal ones measured up to 61 N lift, 24 N m shoulder,
    # 26 N wrist change.
    return SafetyLimits(
        wrist_force_N=45.0, lift_effort_N=100.0, flex_effort_Nm=40.0, bumper_force_N=5.0
    )


@dataclass(frozen=True, slots=True, kw_only=True)
class SafetyParams:
    """The safety stop and the easing off after it (``wholebody.safety``).

    Attributes:
        moving: limits during hand motions and base moves.
        configuration: limits during arm configuration goals.
        ease_back_s: after a stop, go back to the pose this long before it [s].
        ease_max_s: easing off ends after this at the latest [s].
        ease_speed_mps: the base's speed while it backs off [m/s].
    """

    __pydantic_config__ = SPEC_CONFIG
    moving: SafetyLimits = field(default_factory=_moving)
    configuration: SafetyLimits = field(default_factory=_configuration)
    ease_back_s: Annotated[float, Field(gt=0.0, le=2.0)] = 0.3
    ease_max_s: Annotated[float, Field(gt=0.0, le=5.0)] = 0.5
    ease_speed_mps: Annotated[float, Field(gt=0.0, le=0.3)] = 0.05


class SafetyMonitor:
    """Watches the robot's own sensing during one goal.

    Args:
        hsr: the robot.
        limits: the goal kind's limits.
        kinematics: the robot's model, to take the wrist force's change in the
            base frame when it grows (``None``: in the sensor's frame only).
    """

    def __init__(
        self,
        hsr: HSR,
        limits: SafetyLimits,
        kinematics: HSRKinematics | None = None,
    ) -> None:
        self._hsr = hsr
        self._limits = limits
        self._kinematics = kinematics
        self._wrist0 = hsr.wrist_force_N().tolist()
        # The arm at the start, for the sensor's orientation then (computed only
        # when a large change needs it).
        self._arm0 = hsr.joint_positions(ARM_JOINTS).copy()
        self._wrist0_base: NDArray[np.float64] | None = None

    def _sensor_rotation(self, arm: NDArray[np.float64]) -> NDArray[np.float64]:
        """The wrist sensor's orientation in the base frame for these arm joints."""
        assert self._kinematics is not None
        kin = self._kinematics
        q = kin.configuration(dict(zip(ARM_JOINTS, arm.tolist(), strict=True)))
        T_base_sensor = kin.frame_pose(FT_SITE, q)
        return np.asarray(T_base_sensor[:3, :3], dtype=np.float64)

    def wrist_change_N(self) -> float:
        """How much the wrist force has changed since the goal started [N].

        In the sensor's frame; past half the limit (and with the kinematics), in
        the arm's base frame, where a held weight does not turn with the wrist.
        """
        fx, fy, fz = self._hsr.wrist_force_N().tolist()
        return self._wrist_change(fx, fy, fz)

    def _wrist_change(self, fx: float, fy: float, fz: float) -> float:
        """:meth:`wrist_change_N` from a reading of the force [N]."""
        x0, y0, z0 = self._wrist0
        dx, dy, dz = fx - x0, fy - y0, fz - z0
        change = math.sqrt(dx * dx + dy * dy + dz * dz)
        if self._kinematics is None or change <= 0.5 * self._limits.wrist_force_N:
            return change
        if self._wrist0_base is None:
            self._wrist0_base = self._sensor_rotation(self._arm0) @ np.asarray(
                self._wrist0
            )
        arm = self._hsr.joint_positions(ARM_JOINTS)
        now = self._sensor_rotation(arm) @ np.array([fx, fy, fz])
        return float(np.linalg.norm(now - self._wrist0_base))

    def check(self, wrist_change_N: float | None = None) -> str | None:
        """The reason to stop now, with the sensed value and its limit, or ``None``.

        Args:
            wrist_change_N: :meth:`wrist_change_N` when the caller has just read it
                this period (the contact guard does), else ``None`` to read it.
        """
        lim = self._limits
        # One read of everything watched (HSR.safety_readings), then the checks in
        # order: the wrist, the lift, the shoulder, the bumper.
        fx, fy, fz, lift, flex, bumper = self._hsr.safety_readings(WATCHED_JOINTS)
        if wrist_change_N is None:
            wrist = self._wrist_change(fx, fy, fz)
        else:
            wrist = wrist_change_N
        if wrist > lim.wrist_force_N:
            limit = lim.wrist_force_N
            return f"wrist force changed by {wrist:.1f} N (limit {limit:.1f} N)"
        lift, flex = abs(lift), abs(flex)
        if lift > lim.lift_effort_N:
            return f"arm lift effort {lift:.1f} N (limit {lim.lift_effort_N:.1f} N)"
        if flex > lim.flex_effort_Nm:
            return (
                f"shoulder effort {flex:.1f} N m (limit {lim.flex_effort_Nm:.1f} N m)"
            )
        if bumper > lim.bumper_force_N:
            return f"base bumper {bumper:.1f} N (limit {lim.bumper_force_N:.1f} N)"
        return None


#: The joints a pose of the history holds, in one reading.
_ARM_AND_BASE = (*ARM_JOINTS, *BASE_JOINTS)


@dataclass(frozen=True, slots=True)
class _Pose:
    arm: NDArray[np.float64]
    base: NDArray[np.float64]  # x, y, yaw in the odometry frame


class PoseHistory:
    """The arm's and the base's poses of the last moments, one per control period.

    The readings are kept as they were gathered (one array per period, in a ring
    of fixed length); :meth:`oldest` makes a pose of the earliest only when asked
    (after a safety stop).

    Args:
        hsr: the robot.
        length: how many periods to keep.
    """

    def __init__(self, hsr: HSR, length: int) -> None:
        self._hsr = hsr
        self._length = max(1, length)
        self._rows: list[NDArray[np.float64]] = []
        self._next = 0  # where the next reading goes once the ring is full

    def clear(self) -> None:
        """Forget (a new goal starts)."""
        self._rows = []
        self._next = 0

    def read(self) -> NDArray[np.float64]:
        """The arm's and the base's joints now, in one gather (a new array).

        Returns:
            ``ARM_JOINTS`` then ``BASE_JOINTS`` (odometry) [m or rad], what
            :meth:`append` takes.
        """
        return self._hsr.joint_positions(_ARM_AND_BASE)

    def append(self, values: NDArray[np.float64]) -> None:
        """Remember a :meth:`read` (kept, not copied: the caller does not write it)."""
        rows = self._rows
        if len(rows) < self._length:
            rows.append(values)
            return
        rows[self._next] = values
        self._next = (self._next + 1) % self._length

    def record(self) -> None:
        """Remember the pose now."""
        self.append(self.read())

    def oldest(self) -> _Pose | None:
        """The earliest pose kept, or ``None``."""
        if not self._rows:
            return None
        values = self._rows[self._next]
        arm = len(ARM_JOINTS)
        return _Pose(arm=values[:arm].copy(), base=values[arm:].copy())  # odometry


class EaseOff:
    """After a stop: arm and base back to a pose before the contact, slowly, then hold.

    Args:
        hsr: the robot.
        back_to: the pose to return to.
        until_s: sim time by which easing off ends at the latest [s].
        speed_mps: the base's speed [m/s].
    """

    def __init__(
        self, hsr: HSR, back_to: _Pose, *, until_s: float, speed_mps: float
    ) -> None:
        self._hsr = hsr
        self._to = back_to
        self._until_s = until_s
        self._speed = speed_mps
        hsr.command_joint_positions(
            dict(zip(ARM_JOINTS, back_to.arm.tolist(), strict=True))
        )

    def step(self, time_s: float) -> bool:
        """One control period; ``True`` once done (then the robot holds).

        Args:
            time_s: sim time [s].
        """
        hsr = self._hsr
        pose = hsr.base_pose()
        delta = self._to.base[:2] - np.array([pose.x_m, pose.y_m])
        distance = math.sqrt(float(delta @ delta))
        arm_error = float(
            np.max(np.abs(hsr.joint_positions(ARM_JOINTS) - self._to.arm))
        )
        if time_s >= self._until_s or (distance < 0.002 and arm_error < 0.002):
            hsr.hold()
            return True
        if distance >= 0.002:
            v_world = delta / distance * min(self._speed, 2.0 * distance)
            c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
            hsr.command_base_velocity(
                float(c * v_world[0] + s * v_world[1]),
                float(-s * v_world[0] + c * v_world[1]),
                0.0,
            )
        else:
            hsr.stop_base()
        return False
