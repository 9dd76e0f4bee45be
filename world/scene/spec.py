"""Scene files (``configs/scenes/<name>.yaml``) as frozen specs.

A scene is a room: floor, lights, one table (with optional obstacles on it), where
objects are placed, where the robot starts, the overview camera and the physics
settings. The table frame has its origin at the centre of the top surface, x pointing
away from the robot's side of the table, z up.

A room scene adds (docs/world.md, "Rooms"): more ``furniture`` (tables, and solid
blocks such as a sofa or a counter), ``walls`` around the floor, more ``objects``
standing on named surfaces (the table's ``name`` or a piece of furniture's), and
named ``places`` the base can be sent to. Each surface also gives a place of its
own: in front of its near edge (its frame's -x side), facing it.

A scene file may start with ``extends: <scene>``: it then only lists what differs
from that scene (mappings merge key by key, lists replace). This is how variations
(a lower table, an obstacle on the table) are written without code.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field
from ruamel.yaml.comments import CommentedMap

from common import SPEC_CONFIG, ConfigError, configs_dir, line_of, load_yaml, parse_spec
from world.errors import UnknownNameError

__all__ = (
    "FurnitureSpec",
    "LightSpec",
    "ObstacleSpec",
    "OverviewCameraSpec",
    "PhysicsSpec",
    "PlaceSpec",
    "PlacementRegionSpec",
    "RenderingSpec",
    "RobotStartSpec",
    "RoomObjectSpec",
    "SceneSpec",
    "SurfaceFrame",
    "TableSpec",
    "WallsSpec",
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
#: A name of a piece of furniture, a place or a body part: lower case, digits, "_".
_Name = Annotated[str, Field(pattern=r"^[a-z][a-z0-9_]*$", max_length=40)]


@dataclass(frozen=True, slots=True, kw_only=True)
class TableSpec:
    """A four-legged table.

    Attributes:
        name: the table's name in a room (its surface and its place are called
            so; the MuJoCo body stays ``table``).
        standoff_m: its place (``move_to``) is this far from its near edge [m].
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
    name: _Name = "table"
    standoff_m: Annotated[float, Field(ge=0.2, le=3.0)] = 0.45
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
class FurnitureSpec:
    """A piece of furniture standing on the floor of a room.

    Attributes:
        name: unique in the scene (bodies ``furniture_<name>``); surfaces and
            places are called by it.
        kind: ``table`` (a top on four legs: the base sees the legs, the arm the
            top) or ``block`` (solid to the floor: a sofa, a counter, a cabinet).
        size_m: full extents (depth along its x, width along its y, height: the
            top surface's height) [m].
        center_xy_m: world position of its centre [m].
        yaw_deg: world yaw of its frame [deg]; its near edge (where the robot
            stands to use it) is the -x side.
        surface: objects may stand on its top (a sofa's seat: no).
        top_thickness_m, leg_width_m: a table's top and legs [m].
        standoff_m: the base's place in front of it is this far from its near
            edge [m]: far enough for the arm to swing to its preplace or
            pregrasp configuration before ``align`` drives in (the arm swings
            forward below the top; a block's side meets it at 0.45 m).
        friction: sliding friction [-].
        rgba: colour.
    """

    __pydantic_config__ = SPEC_CONFIG
    name: _Name
    kind: Literal["table", "block"] = "table"
    size_m: tuple[_Length, _Length, Annotated[float, Field(gt=0.05, le=3.0)]]
    center_xy_m: tuple[_Coord, _Coord]
    yaw_deg: Annotated[float, Field(ge=-360.0, le=360.0)] = 0.0
    surface: bool = True
    top_thickness_m: Annotated[float, Field(gt=0.0, le=0.5)] = 0.03
    leg_width_m: Annotated[float, Field(gt=0.0, le=1.0)] = 0.05
    standoff_m: Annotated[float, Field(ge=0.2, le=3.0)] = 0.6
    friction: Annotated[float, Field(gt=0.0, le=10.0)] = 0.7
    rgba: RGBA = (0.5, 0.4, 0.3, 1.0)

    def __post_init__(self) -> None:
        if self.kind == "table":
            if self.size_m[2] <= self.top_thickness_m:
                raise ValueError("a table's height must exceed top_thickness_m")
            if min(self.size_m[:2]) <= 2 * self.leg_width_m:
                raise ValueError("a table's size_m must exceed two leg widths")


@dataclass(frozen=True, slots=True, kw_only=True)
class WallsSpec:
    """Walls around a rectangular room (the base laser sees them).

    Attributes:
        size_m: the room's inside extents (x, y) [m].
        center_xy_m: the room's centre [m].
        height_m: wall height [m].
        thickness_m: wall thickness [m].
        rgba: colour.
    """

    __pydantic_config__ = SPEC_CONFIG
    size_m: tuple[_Length, _Length]
    center_xy_m: tuple[_Coord, _Coord] = (0.0, 0.0)
    height_m: Annotated[float, Field(gt=0.1, le=5.0)] = 2.4
    thickness_m: Annotated[float, Field(gt=0.01, le=1.0)] = 0.1
    rgba: RGBA = (0.85, 0.84, 0.8, 1.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class RoomObjectSpec:
    """One more object of a room, standing on a named surface at every reset.

    Attributes:
        object: the object id (``configs/objects/<id>.yaml``).
        on: the surface: the table's ``name`` or a surface furniture's.
        x_from_near_edge_m: depth range from that surface's near edge [m].
        y_m: lateral range in that surface's frame [m].
    """

    __pydantic_config__ = SPEC_CONFIG
    object: str
    on: _Name
    x_from_near_edge_m: tuple[float, float]
    y_m: tuple[float, float]


@dataclass(frozen=True, slots=True, kw_only=True)
class PlaceSpec:
    """A named base pose in the room (``move_to`` drives there).

    Attributes:
        x_m, y_m: position of the base [m].
        yaw_deg: heading [deg].
    """

    __pydantic_config__ = SPEC_CONFIG
    x_m: _Coord
    y_m: _Coord
    yaw_deg: Annotated[float, Field(ge=-360.0, le=360.0)] = 0.0


@dataclass(frozen=True, slots=True, kw_only=True)
class SurfaceFrame:
    """A surface objects stand on: the table or a surface furniture's top.

    Attributes:
        name: the surface's name.
        size_m: top extents (depth along x, width along y) [m].
        T_world_surface: the frame at the top's centre, x away from its near
            edge, z up, (4, 4).
        top_height_m: the top's height [m].
        standoff_m: where the base stands in front of it, from the near edge [m].
    """

    name: str
    size_m: tuple[float, float]
    T_world_surface: NDArray[np.float64]
    top_height_m: float
    standoff_m: float

    def place(self) -> PlaceSpec:
        """The base pose in front of the near edge, facing the surface."""
        T = self.T_world_surface
        x_axis = T[:2, 0]
        centre = T[:2, 3] - x_axis * (0.5 * self.size_m[0] + self.standoff_m)
        yaw = math.degrees(math.atan2(x_axis[1], x_axis[0]))
        return PlaceSpec(x_m=float(centre[0]), y_m=float(centre[1]), yaw_deg=yaw)

    def contains_xy(self, xy: NDArray[np.float64], margin_m: float = 0.0) -> bool:
        """Whether a world point lies over the top (shrunk by ``margin_m``)."""
        local = self.T_world_surface[:2, :2].T @ (
            np.asarray(xy, dtype=float)[:2] - self.T_world_surface[:2, 3]
        )
        return bool(
            abs(local[0]) <= 0.5 * self.size_m[0] - margin_m
            and abs(local[1]) <= 0.5 * self.size_m[1] - margin_m
        )


@dataclass(frozen=True, slots=True, kw_only=True)
class SceneSpec:
    """A room with a table (and, in a room scene, more furniture and objects).

    Attributes:
        name: scene name (the file stem).
        description: one line for people.
        table: the table the trial's object is placed on.
        obstacles: static boxes on the table.
        furniture: more furniture on the floor.
        walls: walls around the floor, or none.
        objects: more objects, each on a named surface (the trial's object is
            placed by ``placement`` on the table).
        places: named base poses (each surface has one of its own too).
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
    furniture: tuple[FurnitureSpec, ...] = ()
    walls: WallsSpec | None = None
    objects: tuple[RoomObjectSpec, ...] = ()
    places: Mapping[_Name, PlaceSpec] = field(default_factory=dict)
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
        named = [self.table.name, *(f.name for f in self.furniture), *self.places]
        if len(set(named)) != len(named):
            raise ValueError(
                f"the table, furniture and place names must be unique (got {named})"
            )

    def surfaces(self) -> dict[str, SurfaceFrame]:
        """Every surface objects may stand on, by name (the table first)."""
        t = self.table
        out = {
            t.name: SurfaceFrame(
                name=t.name,
                size_m=t.top_size_m,
                T_world_surface=_frame(t.center_xy_m, t.yaw_deg, t.top_height_m),
                top_height_m=t.top_height_m,
                standoff_m=t.standoff_m,
            )
        }
        for f in self.furniture:
            if f.surface:
                out[f.name] = SurfaceFrame(
                    name=f.name,
                    size_m=(f.size_m[0], f.size_m[1]),
                    T_world_surface=_frame(f.center_xy_m, f.yaw_deg, f.size_m[2]),
                    top_height_m=f.size_m[2],
                    standoff_m=f.standoff_m,
                )
        return out

    def all_places(self) -> dict[str, PlaceSpec]:
        """Every named base pose: ``start``, each surface's, then ``places``."""
        start = self.robot_start
        out = {"start": PlaceSpec(x_m=start.x_m, y_m=start.y_m, yaw_deg=start.yaw_deg)}
        out.update({name: s.place() for name, s in self.surfaces().items()})
        out.update(self.places)
        return out


def _frame(
    center_xy: tuple[float, float], yaw_deg: float, z: float
) -> NDArray[np.float64]:
    yaw = math.radians(yaw_deg)
    c, s = math.cos(yaw), math.sin(yaw)
    T = np.eye(4)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:3, 3] = (center_xy[0], center_xy[1], z)
    return T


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
    _check_room(spec, data, path)
    _check_camera(spec, data, path)
    return spec


def _check_room(spec: SceneSpec, data: Any, path: Path) -> None:
    """Room objects must name a known object and a surface, their region on it."""
    from world.scene.objects import available_objects

    surfaces = spec.surfaces()
    known = available_objects()
    for i, entry in enumerate(spec.objects):
        if entry.object not in known:
            raise UnknownNameError(
                "object",
                entry.object,
                known,
                source=path,
                line=line_of(data, ("objects", i, "object")),
            )
        surface = surfaces.get(entry.on)
        if surface is None:
            raise UnknownNameError(
                "surface",
                entry.on,
                tuple(surfaces),
                source=path,
                line=line_of(data, ("objects", i, "on")),
                fix="Name the table or a furniture with surface: true",
            )
        depth, width = surface.size_m
        for key, (low, high), (lo, hi) in (
            ("x_from_near_edge_m", entry.x_from_near_edge_m, (0.0, depth)),
            ("y_m", entry.y_m, (-0.5 * width, 0.5 * width)),
        ):
            if not lo <= low <= high <= hi:
                raise ConfigError(
                    f"objects[{i}].{key} {[low, high]} is not a range (low, high) on "
                    f"the {depth} x {width} m top of {entry.on!r}, within "
                    f"[{lo:g}, {hi:g}]",
                    source=path,
                    line=line_of(data, ("objects", i, key)),
                )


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
