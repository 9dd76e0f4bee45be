"""The robot parameters file (``configs/robots/<name>.yaml``) as frozen specs.

The MJCF (``world/assets/hsrb/hsrb.xml``) holds what the robot *is* (links, joints,
limits, masses); this file holds how its simulated drivers behave (servo gains,
velocity and acceleration limits, gripper force) and its named arm configurations.
A scene built by :func:`world.scene.compose.build_scene` writes the servo gains from
here into
the model.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any

from pydantic import Field

from common import SPEC_CONFIG, configs_dir, line_of, load_yaml, parse_spec
from world.errors import UnknownNameError, WorldConfigError
from world.robot.depth_model import DepthModelParams
from world.robot.names import ARM_JOINTS, GRIPPER_JOINT, HEAD_JOINTS, SERVO_JOINTS
from world.wholebody.params import WholeBodyParams

__all__ = (
    "BaseLimitsSpec",
    "CameraSpec",
    "GripperSpec",
    "RobotSpec",
    "ServoSpec",
    "available_robots",
    "load_robot_spec",
)


@dataclass(frozen=True, slots=True, kw_only=True)
class ServoSpec:
    """Velocity servo of one joint.

    The velocity command integrates into a set point; a PD servo tracks it:
    ``effort = kp * (setpoint - q) - kv * qdot``, clipped to ``max_effort``.
    Units are per joint type: metres and newtons for slides, radians and
    newton-metres for hinges.

    Attributes:
        max_velocity: commanded speed limit [m/s or rad/s].
        max_acceleration: acceleration limit of position commands [m/s^2 or
            rad/s^2] (velocity commands are passed through).
        kp: stiffness [N/m or N m/rad].
        kv: damping [N s/m or N m s/rad].
        max_effort: force or torque limit [N or N m].
    """

    __pydantic_config__ = SPEC_CONFIG
    max_velocity: float
    max_acceleration: float
    kp: float
    kv: float
    max_effort: float

    def __post_init__(self) -> None:
        for name in ("max_velocity", "max_acceleration", "kp", "kv", "max_effort"):
            if getattr(self, name) <= 0.0:
                raise ValueError(f"{name} must be positive")


@dataclass(frozen=True, slots=True, kw_only=True)
class BaseLimitsSpec:
    """Limits of the base velocity command, in the base frame.

    Attributes:
        max_linear_speed_mps: per-axis limit of vx and vy [m/s].
        max_angular_speed_radps: limit of the yaw rate [rad/s].
        max_linear_acceleration_mps2: per-axis acceleration limit [m/s^2].
        max_angular_acceleration_radps2: yaw acceleration limit [rad/s^2].
    """

    __pydantic_config__ = SPEC_CONFIG
    max_linear_speed_mps: float
    max_angular_speed_radps: float
    max_linear_acceleration_mps2: float
    max_angular_acceleration_radps2: float


@dataclass(frozen=True, slots=True, kw_only=True)
class GripperSpec:
    """The gripper: a position servo on ``hand_motor_joint`` with a torque limit.

    Attributes:
        kp_Nm_per_rad: servo stiffness [N m/rad].
        kv_Nms_per_rad: servo damping [N m s/rad].
        max_torque_Nm: torque limit of the motor [N m]; bounds every grip.
        max_velocity_radps: rate limit of position commands [rad/s].
        default_effort_N: grip force per finger of :meth:`HSR.grasp` [N].
        proximal_length_m: proximal pivot to distal pivot, the width formula's
            0.070 [m].
        tip_offset_m: the width formula's 0.002194 [m].
    """

    __pydantic_config__ = SPEC_CONFIG
    kp_Nm_per_rad: float
    kv_Nms_per_rad: float
    max_torque_Nm: float
    max_velocity_radps: float
    default_effort_N: float
    proximal_length_m: float = 0.070
    tip_offset_m: float = 0.002194

    def angle_for_width(self, width_m: float) -> float:
        """``hand_motor_joint`` angle for a fingertip opening [rad] (facts' inverse).

        ``q = asin((width / 2 - tip_offset) / proximal_length)``, clipped to the joint.

        Args:
            width_m: fingertip opening [m].

        Returns:
            The motor angle [rad].
        """
        s = (0.5 * width_m - self.tip_offset_m) / self.proximal_length_m
        return math.asin(min(1.0, max(-1.0, s)))


@dataclass(frozen=True, slots=True, kw_only=True)
class CameraSpec:
    """The head RGB-D camera.

    Attributes:
        width_px, height_px: image size [px].
        focal_px: focal length, fx = fy [px] (MuJoCo renders square pixels).
        depth_range_m: valid depth (near, far) [m]; pixels outside read 0 (no
            return).
        depth_model: the depth sensor's noise, quantisation and holes
            (:mod:`world.robot.depth_model`); ``enabled: false`` for the
            rendered depth.
    """

    __pydantic_config__ = SPEC_CONFIG
    width_px: Annotated[int, Field(gt=0)]
    height_px: Annotated[int, Field(gt=0)]
    focal_px: Annotated[float, Field(gt=0.0)]
    depth_range_m: tuple[
        Annotated[float, Field(ge=0.0)], Annotated[float, Field(gt=0.0)]
    ]
    depth_model: DepthModelParams = field(default_factory=DepthModelParams)

    def __post_init__(self) -> None:
        near, far = self.depth_range_m
        if not near < far:
            raise ValueError(f"depth_range_m needs near < far, got {near}, {far}")


@dataclass(frozen=True, slots=True, kw_only=True)
class RobotSpec:
    """Everything the simulated robot's drivers need, from one YAML file.

    Attributes:
        name: robot name (the file stem).
        driver_period_s: period of the simulated drivers [s] (the real robot's
            controllers run at 100 Hz).
        servos: servo of every base, arm and head joint, by joint name.
        base: base velocity and acceleration limits.
        gripper: gripper servo and force.
        camera: head camera intrinsics and depth range.
        configurations: named joint configurations (arm, head, gripper joints in
            [m] or [rad]), e.g. ``neutral``, ``go``, ``pregrasp_dining_table``.
        wholebody: the whole-body server's parameters (sigma_l, sigma_h, gains).
        low_surface_below_m: surfaces lower than this are low [m]: their own
            pregrasp, base reach and primitives (``skills.surface``); the one
            place the threshold is written.
    """

    __pydantic_config__ = SPEC_CONFIG
    name: str
    driver_period_s: float
    servos: Mapping[str, ServoSpec]
    base: BaseLimitsSpec
    gripper: GripperSpec
    camera: CameraSpec
    configurations: Mapping[str, Mapping[str, float]]
    low_surface_below_m: Annotated[float, Field(gt=0.0)]
    wholebody: WholeBodyParams = field(default_factory=WholeBodyParams)

    def configuration(self, name: str) -> Mapping[str, float]:
        """Return the named configuration.

        Raises:
            UnknownNameError: no configuration of that name.
        """
        try:
            return self.configurations[name]
        except KeyError:
            raise UnknownNameError(
                "robot configuration",
                name,
                self.configurations,
                fix=f"Use a configuration defined in configs/robots/{self.name}.yaml",
            ) from None


def available_robots() -> tuple[str, ...]:
    """Names of the robot files in ``configs/robots/``."""
    return tuple(sorted(p.stem for p in (configs_dir() / "robots").glob("*.yaml")))


def load_robot_spec(name_or_path: str | Path = "hsrb") -> RobotSpec:
    """Load a robot parameters file by name (``configs/robots/<name>.yaml``) or path.

    Args:
        name_or_path: a robot name or a path to a YAML file.

    Returns:
        The validated spec.

    Raises:
        UnknownNameError: no robot of that name.
        common.ConfigError: the file is malformed (file, line, allowed keys).
    """
    path = _resolve(name_or_path)
    data = load_yaml(path, what="robot file")
    spec = parse_spec(RobotSpec, data, source=path, what="robot file")
    _check_names(spec, data, path)
    return spec


def _resolve(name_or_path: str | Path) -> Path:
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml"):
        return path
    candidate = configs_dir() / "robots" / f"{name_or_path}.yaml"
    if not candidate.is_file():
        raise UnknownNameError("robot", str(name_or_path), available_robots())
    return candidate


def _check_names(spec: RobotSpec, data: Any, path: Path) -> None:
    missing = [j for j in SERVO_JOINTS if j not in spec.servos]
    extra = [j for j in spec.servos if j not in SERVO_JOINTS]
    if missing or extra:
        bad = extra[0] if extra else None
        raise WorldConfigError(
            f"servos must name exactly the base, arm and head joints; "
            f"missing {missing}, unknown {extra}",
            source=path,
            line=line_of(data, ("servos", bad) if bad else ("servos",)),
            choices=SERVO_JOINTS,
        )
    allowed = (*ARM_JOINTS, *HEAD_JOINTS, GRIPPER_JOINT)
    for config, joints in spec.configurations.items():
        for joint in joints:
            if joint not in allowed:
                raise WorldConfigError(
                    f"configuration {config!r} names unknown joint {joint!r}",
                    source=path,
                    line=line_of(data, ("configurations", config, joint)),
                    choices=allowed,
                )
    if spec.driver_period_s <= 0.0:
        raise WorldConfigError(
            "driver_period_s must be positive",
            source=path,
            line=line_of(data, ("driver_period_s",)),
        )
