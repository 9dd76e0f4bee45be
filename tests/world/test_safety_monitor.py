"""The safety stop's wrist check: a held weight turning with the wrist is no contact."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from world.wholebody.safety import SafetyLimits, SafetyMonitor

LIMITS = SafetyLimits(
    wrist_force_N=8.0, lift_effort_N=18.0, flex_effort_Nm=5.0, bumper_force_N=5.0
)
#: A 0.5 kg object's weight, as the wrist sensor reads it with the hand level.
WEIGHT_N = 15.0


def _rot_y(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


@dataclass
class _Robot:
    """The wrist turned by ``angle`` about y, holding a weight (and a push)."""

    angle: float = 0.0
    push_base: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def wrist_force_N(self) -> np.ndarray:
        weight_base = np.array([0.0, 0.0, -WEIGHT_N])
        return _rot_y(self.angle).T @ (weight_base + self.push_base)

    def joint_positions(self, names: tuple[str, ...]) -> np.ndarray:
        return np.full(len(names), self.angle)


class _Kinematics:
    """The sensor's pose: turned about y by the (fake) joints' angle."""

    def configuration(self, positions: dict[str, float]) -> np.ndarray:
        return np.array([next(iter(positions.values()))])

    def frame_pose(self, frame: str, q: np.ndarray) -> np.ndarray:
        T = np.eye(4)
        T[:3, :3] = _rot_y(float(q[0]))
        return T


def test_a_turning_held_weight_is_not_a_contact() -> None:
    robot = _Robot()
    plain = SafetyMonitor(robot, LIMITS)  # type: ignore[arg-type]
    compensated = SafetyMonitor(robot, LIMITS, _Kinematics())  # type: ignore[arg-type]
    robot.angle = 0.6  # the wrist turns as the hand moves in to place
    assert plain.wrist_change_N() > LIMITS.wrist_force_N  # the old false stop
    assert compensated.wrist_change_N() < 1e-9


def test_a_push_is_still_felt_when_the_wrist_turns() -> None:
    robot = _Robot()
    compensated = SafetyMonitor(robot, LIMITS, _Kinematics())  # type: ignore[arg-type]
    robot.angle = 0.6
    robot.push_base = np.array([9.0, 0.0, 0.0])  # the object meets the counter
    assert compensated.wrist_change_N() > LIMITS.wrist_force_N
    # Below half the limit the sensor-frame change is used as it is (no model).
    small = _Robot()
    monitor = SafetyMonitor(small, LIMITS, _Kinematics())  # type: ignore[arg-type]
    small.push_base = np.array([3.0, 0.0, 0.0])
    assert monitor.wrist_change_N() == np.linalg.norm([3.0, 0.0, 0.0])
