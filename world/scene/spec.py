"""Scene files (``configs/scenes/<name>.yaml``) as frozen specs.

A scene is a room: floor, lights, one table (with optional obstacles on it), where
objects are placed, where the robot starts, the overview camera and the physics
settings. The table frame has its origin at the centre of the top surface, x pointing
away from the robot's side of the table, z up.

A scene file may start with ``extends: <scene>``: it then only lists what differs
from that scene (mappings merge key by key, lists replace). This is how variations
(a lower table, an obstacle on the table) are written without code.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field
from ruamel.yaml.comments import CommentedMap

from common import SPEC_CONFIG, ConfigError, configs_dir, line_of, load_yaml, parse_spec
from world.errors import UnknownNameError

__all__ = (
    "LightSpec",
    "ObstacleSpec",
    "OverviewCameraSpec",
    "PhysicsSpec",
    "PlacementRegionSpec",
    "RenderingSpec",
    "RobotStartSpec",
    "SceneSpec",
    "TableSpec",
    "available_scenes",
    "load_scene_spec",
)

#: A colour channel in [0, 1].
_Channel = Annotated[float, Field(ge=0.0, le=1.0)]
RGBA = tuple[_Channel, _Channel, _Channel, _Channel]
#: A length of a piece of furniture [m]: positive, at most a room.
_Length = Annotated[float, Field(gt=0.0, le=20.0)]
#: A position in the room [m].
_Coord = Annotated[float, Field(ge=-50.0, le=50.0)]


@dataclass(frozen=True, slots=True, kw_only=True)
class TableSpec:
    """A four-legged table.

    Attributes:
        top_height_m: height of the top surface above the floor [m].
        top_size_m: top extents (depth along table x, width along table y) [m].
        top_thickness_m: thickness of the top [m].
        leg_width_m: square leg side [m].
        center_xy_m: world position of the top's centre [m].
        yaw_deg: world yaw of the table frame [deg].
        friction: sliding friction of the top [-].
        rgba: colour.
    """

    __pydantic_config__ = SPEC_CONFIG
    top_height_m: Annotated[float, Field(gt=0.05, le=2.0)]
    top_size_m: tuple[_Length, _Length]
    top_thickness_m: Annotated[float, Field(gt=0.0, le=0.5)] = 0.03
    leg_width_m: Annotated[float, Field(gt=0.0, le=1.0)] = 0.05
    center_xy_m: tuple[_Coord, _Coord]
    yaw_deg: Annotated[float, Field(ge=-360.0, le=360.0)] = 0.0
    friction: Annotated[float, Field(gt=0.0, le=10.0)] = 0.7
    rgba: RGBA = (0.55, 0.36, 0.2, 1.0)

    def __post_init__(self) -> None:
        if self.top_height_m <= self.top_thickness_m:
            raise ValueError("top_height_m must exceed top_thickness_m")
        if min(self.top_size_m) <= 2 * self.leg_width_m:
            raise ValueError("top_size_m must exceed two leg widths")


@dataclass(frozen=True, slots=True, kw_only=True)
class ObstacleSpec:
    """A static box standing on the table top (for variations and fault injection).

    Attributes:
        name: unique name (the geom is ``obstacle_<name>``).
        size_m: full extents (x, y, z) [m].
        center_xy_m: centre in the table frame [m].
        yaw_deg: yaw in the table frame [deg].
        rgba: colour.
    """

    __pydantic_config__ = SPEC_CONFIG
    name: str
    size_m: tuple[_Length, _Length, _Length]
    center_xy_m: tuple[_Coord, _Coord]
    yaw_deg: Annotated[float, Field(ge=-360.0, le=360.0)] = 0.0
    rgba: RGBA = (0.4, 0.4, 0.45, 1.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class PlacementRegionSpec:
    """Where the object is placed at reset, in the table frame.

    Attributes:
        x_from_near_edge_m: depth range measured from the table edge facing the
            robot [m].
        y_m: lateral range (table y) [m].
        max_attempts: rejection-sampling budget.
        drop_height_m: gap between object and top when released [m].
        settle_s: simulated time the object settles before the trial [s].
    """

    __pydantic_config__ = SPEC_CONFIG
    x_from_near_edge_m: tuple[float, float]
    y_m: tuple[float, float]
    max_attempts: Annotated[int, Field(ge=1, le=10_000)] = 100
    drop_height_m: Annotated[float, Field(ge=0.0, le=0.5)] = 0.002
    settle_s: Annotated[float, Field(gt=0.0, le=60.0)] = 1.0


@dataclass(frozen=True, slots=True, kw_only=True)
class RobotStartSpec:
    """The robot's pose at the start of every trial.

    Attributes:
        x_m, y_m, yaw_deg: base pose in the world [m, m, deg].
        configuration: a named arm configuration of the robot file.
        head_pan_rad, head_tilt_rad: head joints [rad] (negative tilt looks down).
        gripper_width_m: opening between the fingertips [m].
    """

    __pydantic_config__ = SPEC_CONFIG
    x_m: float = 0.0
    y_m: float = 0.0
    yaw_deg: float = 0.0
    configuration: str = "neutral"
    head_pan_rad: float = 0.0
    head_tilt_rad: float = -0.6
    gripper_width_m: float = 0.1


@dataclass(frozen=True, slots=True, kw_only=True)
class OverviewCameraSpec:
    """A fixed camera that shows the whole scene.

    Attributes:
        pos_m: camera position in the world [m].
        target_m: the point it looks at [m].
        fovy_deg: vertical field of view [deg].
    """

    __pydantic_config__ = SPEC_CONFIG
    pos_m: tuple[float, float, float]
    target_m: tuple[float, float, float]
    fovy_deg: Annotated[float, Field(gt=1.0, lt=180.0)] = 50.0


@dataclass(frozen=True, slots=True, kw_only=True)
class LightSpec:
    """A light. Attributes: pos_m, dir, directional, diffuse, castshadow."""

    __pydantic_config__ = SPEC_CONFIG
    pos_m: tuple[float, float, float]
    dir: tuple[float, float, float] = (0.0, 0.0, -1.0)
    directional: bool = False
    diffuse: tuple[float, float, float] = (0.6, 0.6, 0.6)
    castshadow: bool = False


@dataclass(frozen=True, slots=True, kw_only=True)
class PhysicsSpec:
    """MuJoCo solver settings; the reasons for the defaults are in docs/world.md.

    Attributes:
        timestep_s: physics step [s]; controller periods must be multiples of it.
        integrator: MuJoCo integrator.
        cone: friction cone.
        impratio: friction-to-normal impedance ratio (elliptic cones).
        solver: constraint solver.
        iterations, ls_iterations: solver and line-search iterations.
        tolerance: solver tolerance.
        noslip_iterations: post-solve no-slip iterations (0: off).
        sleep: let bodies at rest sleep (skips their collision and solve).
    """

    __pydantic_config__ = SPEC_CONFIG
    timestep_s: Annotated[float, Field(gt=0.0, le=0.05)] = 0.005
    integrator: Literal["euler", "implicitfast", "implicit", "rk4"] = "implicitfast"
    cone: Literal["pyramidal", "elliptic"] = "elliptic"
    impratio: Annotated[float, Field(ge=1.0, le=1000.0)] = 10.0
    solver: Literal["newton", "cg", "pgs"] = "newton"
    iterations: Annotated[int, Field(ge=1, le=10_000)] = 50
    ls_iterations: Annotated[int, Field(ge=1, le=1_000)] = 20
    tolerance: Annotated[float, Field(ge=0.0, le=1.0)] = 1e-8
    noslip_iterations: Annotated[int, Field(ge=0, le=1_000)] = 0
    sleep: bool = True


@dataclass(frozen=True, slots=True, kw_only=True)
class RenderingSpec:
    """Offscreen rendering settings.

    Attributes:
        msaa_samples: multisample anti-aliasing samples of offscreen images. 4
            blends edge pixels as a real lens does (perception is tuned on it); 0
            renders an RGB-D frame about twice as fast on the CPU (docs/world.md)
            but leaves aliased, mixed-colour edge pixels.
    """

    __pydantic_config__ = SPEC_CONFIG
    msaa_samples: Annotated[int, Field(ge=0, le=16)] = 4

    def __post_init__(self) -> None:
        if self.msaa_samples not in (0, 1, 2, 4, 8, 16):
            raise ValueError("msaa_samples must be one of 0, 1, 2, 4, 8, 16")


@dataclass(frozen=True, slots=True, kw_only=True)
class SceneSpec:
    """A room with one table.

    Attributes:
        name: scene name (the file stem).
        description: one line for people.
        table: the table objects are placed on.
        obstacles: static boxes on the table.
        placement: where objects are placed.
        robot_start: the robot's start pose.
        pregrasp_configuration: the robot configuration for grasping from this
            table (one per surface, as in the paper).
        overview_camera: the fixed camera of ``lucy view``.
        lights: lights.
        floor_size_m: half extents of the floor plane (x, y) [m].
        physics: solver settings.
        rendering: offscreen rendering settings.
    """

    __pydantic_config__ = SPEC_CONFIG
    name: str
    description: str = ""
    table: TableSpec
    obstacles: tuple[ObstacleSpec, ...] = ()
    placement: PlacementRegionSpec
    robot_start: RobotStartSpec = RobotStartSpec()
    pregrasp_configuration: str
    overview_camera: OverviewCameraSpec
    lights: tuple[LightSpec, ...] = (
        LightSpec(pos_m=(0.5, -0.5, 3.0), dir=(0.0, 0.3, -1.0), directional=True),
    )
    floor_size_m: tuple[_Length, _Length] = (4.0, 4.0)
    physics: PhysicsSpec = PhysicsSpec()
    rendering: RenderingSpec = RenderingSpec()

    def __post_init__(self) -> None:
        names = [o.name for o in self.obstacles]
        if len(set(names)) != len(names):
            raise ValueError(f"obstacle names must be unique (got {names})")


def available_scenes() -> tuple[str, ...]:
    """Names of the scene files in ``configs/scenes/``."""
    return tuple(sorted(p.stem for p in (configs_dir() / "scenes").glob("*.yaml")))


def load_scene_spec(name_or_path: str | Path) -> SceneSpec:
    """Load a scene by name (``configs/scenes/<name>.yaml``) or path.

    Args:
        name_or_path: a scene name or a path to a YAML file.

    Returns:
        The validated spec, with ``extends`` resolved.

    Raises:
        UnknownNameError: no scene of that name (the message lists them all).
        common.ConfigError: the file is malformed (file, line, allowed keys), or
            its ``extends`` chain loops.
    """
    path = _resolve(name_or_path)
    data = _load_merged(path, ())
    spec = parse_spec(SceneSpec, data, source=path, what="scene file")
    _check_configurations(spec, data, path)
    _check_region(spec, data, path)
    _check_camera(spec, data, path)
    return spec


def _check_region(spec: SceneSpec, data: Any, path: Path) -> None:
    """The placement region must lie on the table top, each range (low, high)."""
    depth, width = spec.table.top_size_m
    region = spec.placement
    for key, (low, high), (lo, hi) in (
        ("x_from_near_edge_m", region.x_from_near_edge_m, (0.0, depth)),
        ("y_m", region.y_m, (-0.5 * width, 0.5 * width)),
    ):
        if not lo <= low <= high <= hi:
            raise ConfigError(
                f"placement.{key} {[low, high]} is not a range (low, high) on the "
                f"{depth} x {width} m table top, within [{lo:g}, {hi:g}]",
                source=path,
                line=line_of(data, ("placement", key)),
                fix="Keep x_from_near_edge_m within [0, depth] and y_m within "
                "[-width/2, width/2]",
            )


def _check_camera(spec: SceneSpec, data: Any, path: Path) -> None:
    cam = spec.overview_camera
    if abs(cam.pos_m[0] - cam.target_m[0]) + abs(cam.pos_m[1] - cam.target_m[1]) < 1e-9:
        raise ConfigError(
            "overview_camera looks straight down (pos_m is above target_m)",
            source=path,
            line=line_of(data, ("overview_camera", "pos_m")),
            fix="Move overview_camera.pos_m sideways from target_m",
        )


def _check_configurations(spec: SceneSpec, data: Any, path: Path) -> None:
    """The named arm configurations must exist in the robot file."""
    from world.robot.spec import load_robot_spec

    robot = load_robot_spec()
    for loc, name in (
        (("robot_start", "configuration"), spec.robot_start.configuration),
        (("pregrasp_configuration",), spec.pregrasp_configuration),
    ):
        if name not in robot.configurations:
            line = line_of(data, loc) or line_of(data, loc[:1])
            raise UnknownNameError(
                "robot configuration",
                name,
                robot.configurations,
                source=path,
                line=line,
                fix=f"Use a configuration defined in configs/robots/{robot.name}.yaml",
            )


def _resolve(name_or_path: str | Path) -> Path:
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml"):
        return path
    candidate = configs_dir() / "scenes" / f"{name_or_path}.yaml"
    if not candidate.is_file():
        raise UnknownNameError("scene", str(name_or_path), available_scenes())
    return candidate


def _load_merged(path: Path, chain: tuple[Path, ...]) -> Any:
    data: Any = load_yaml(path, what="scene file")
    if not isinstance(data, CommentedMap) or "extends" not in data:
        return data
    base_name = data["extends"]
    if not isinstance(base_name, str):
        raise ConfigError(
            "extends must be a scene name",
            source=path,
            line=line_of(data, ("extends",)),
            choices=available_scenes(),
        )
    try:
        base_path = _resolve(base_name)
    except UnknownNameError as exc:
        raise ConfigError(
            f"extends names unknown scene {base_name!r}",
            source=path,
            line=line_of(data, ("extends",)),
            choices=exc.available,
        ) from None
    resolved = (*chain, path.resolve())
    if base_path.resolve() in resolved:
        raise ConfigError(
            f"extends loops back to {base_path.name}",
            source=path,
            line=line_of(data, ("extends",)),
        )
    base = _load_merged(base_path, resolved)
    override = CommentedMap((k, v) for k, v in data.items() if k != "extends")
    override._yaml_set_line_col(data.lc.line, data.lc.col)
    for key in override:
        override.lc.add_kv_line_col(key, data.lc.data[key])
    return _merge(base, override)


def _merge(base: Any, override: Any) -> Any:
    """Deep merge: mappings merge key by key (override wins), anything else replaces.

    The override's nodes are kept, so errors point at the overriding file's lines.
    """
    if not (isinstance(base, Mapping) and isinstance(override, CommentedMap)):
        return override
    merged = override
    for key, value in base.items():
        if key not in override:
            merged[key] = value
        else:
            merged[key] = _merge(value, override[key])
    return merged
