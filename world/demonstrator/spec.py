"""Demonstration files (``configs/demos/<name>.yaml``) as frozen specs.

A demonstration file says where the demonstration happens (scene, an object on the
table for context, where the robot looks), what the demonstrator holds (an ArUco
grid board and where the demonstrated grasp point is relative to it) and the path:
waypoints of the grasp frame in the robot's base frame (``base_footprint``: x
forward, y left, z up) with times, interpolated smoothly
(:class:`world.demonstrator.path.DemonstratorPath`).

Orientations are written as ``rpy_deg``: extrinsic x-y-z Euler angles in degrees,
``R = Rz(yaw) Ry(pitch) Rx(roll)`` (the ROS / URDF ``rpy`` convention).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from scipy.spatial.transform import Rotation

from common import SPEC_CONFIG, ConfigError, line_of, load_yaml, parse_spec
from common.errors import UnknownNameError as CommonUnknownNameError

__all__ = (
    "BoardSpec",
    "DemoSpec",
    "PlacementSpec",
    "PoseSpec",
    "WaypointSpec",
    "load_demo_spec",
)

#: ArUco dictionaries a board may use (cv2.aruco predefined dictionaries).
ArucoDictionary = Literal[
    "DICT_4X4_50",
    "DICT_4X4_100",
    "DICT_5X5_50",
    "DICT_5X5_100",
    "DICT_6X6_50",
    "DICT_6X6_100",
    "DICT_APRILTAG_36h11",
]


@dataclass(frozen=True, slots=True, kw_only=True)
class PoseSpec:
    """A rigid pose.

    Attributes:
        xyz_m: translation [m].
        rpy_deg: extrinsic x-y-z Euler angles [deg] (module docstring).
    """

    __pydantic_config__ = SPEC_CONFIG
    xyz_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @property
    def matrix(self) -> np.ndarray:
        """The pose as a (4, 4) homogeneous transform."""
        T = np.eye(4)
        T[:3, :3] = Rotation.from_euler("xyz", self.rpy_deg, degrees=True).as_matrix()
        T[:3, 3] = self.xyz_m
        return T


@dataclass(frozen=True, slots=True, kw_only=True)
class WaypointSpec:
    """The grasp frame at one instant of the demonstration.

    Attributes:
        t_s: time from the start of the demonstration [s].
        xyz_m: position in ``base_footprint`` [m].
        rpy_deg: orientation in ``base_footprint`` [deg] (module docstring).
    """

    __pydantic_config__ = SPEC_CONFIG
    t_s: float
    xyz_m: tuple[float, float, float]
    rpy_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class BoardSpec:
    """An ArUco grid board (``cv2.aruco.GridBoard``) printed on a plate.

    Attributes:
        dictionary: the ArUco dictionary.
        markers: markers per row and per column (columns, rows).
        marker_length_m: side of one marker [m].
        separation_m: gap between neighbouring markers [m].
        margin_m: white border around the grid [m] (the detector needs a quiet
            zone around each marker).
        first_marker_id: id of the top-left marker; the others follow row by row.
        texture_px_per_m: resolution of the printed texture [px/m].
    """

    __pydantic_config__ = SPEC_CONFIG
    dictionary: ArucoDictionary = "DICT_4X4_50"
    markers: tuple[int, int] = (4, 3)
    marker_length_m: float = 0.035
    separation_m: float = 0.007
    margin_m: float = 0.012
    first_marker_id: int = 0
    texture_px_per_m: float = 4000.0

    def __post_init__(self) -> None:
        if min(self.markers) < 1:
            raise ValueError("markers must be at least (1, 1)")
        if self.marker_length_m <= 0.0 or self.separation_m < 0.0 or self.margin_m < 0:
            raise ValueError("marker_length_m > 0, separation_m >= 0, margin_m >= 0")
        if self.texture_px_per_m * self.marker_length_m < 24:
            raise ValueError("texture_px_per_m gives fewer than 24 px per marker")
        if self.first_marker_id < 0:
            raise ValueError("first_marker_id must be >= 0")

    @property
    def grid_size_m(self) -> tuple[float, float]:
        """Width and height of the marker grid, without the margin [m]."""
        cols, rows = self.markers
        return (
            cols * self.marker_length_m + (cols - 1) * self.separation_m,
            rows * self.marker_length_m + (rows - 1) * self.separation_m,
        )

    @property
    def plate_size_m(self) -> tuple[float, float]:
        """Width and height of the plate, margin included [m]."""
        w, h = self.grid_size_m
        return w + 2.0 * self.margin_m, h + 2.0 * self.margin_m


@dataclass(frozen=True, slots=True, kw_only=True)
class PlacementSpec:
    """Where the context object stands, in the table frame (``world.scene.placement``).

    Attributes:
        x_from_near_edge_m: depth from the table edge facing the robot [m].
        y_m: lateral position [m].
        yaw_deg: yaw in the table frame [deg].
    """

    __pydantic_config__ = SPEC_CONFIG
    x_from_near_edge_m: float
    y_m: float = 0.0
    yaw_deg: float = 0.0


@dataclass(frozen=True, slots=True, kw_only=True)
class DemoSpec:
    """One demonstration to record.

    Attributes:
        name: the demonstration's name (the file stem).
        description: one line, copied into the CSV and the primitive's provenance.
        scene: the scene (``configs/scenes``) the robot stands in at its start.
        object: an object (``configs/objects``) on the table for context; the
            demonstrated path should end at its grasp point.
        object_placement: where the object stands.
        robot: the robot file.
        look_at_m: the point in ``base_footprint`` the head looks at while
            recording [m].
        rate_hz: camera frame rate [Hz], 1 to 100 (and at most the physics rate).
        seed: seeds the scene reset.
        board: the marker board the demonstrator holds.
        board_in_grasp: pose of the board frame in the grasp frame (the board's
            offset from the demonstrated grasp point); the recorder applies its
            inverse to the tracked board. The board frame has its origin at the
            plate's centre, x to the right and y up as read from the front, z out
            of the printed face.
        path: the grasp frame's waypoints, the first at ``t_s = 0``.
    """

    __pydantic_config__ = SPEC_CONFIG
    name: str
    description: str = ""
    scene: str
    object: str
    object_placement: PlacementSpec
    robot: str = "hsrb"
    look_at_m: tuple[float, float, float]
    rate_hz: float = 30.0
    seed: int = 0
    board: BoardSpec = BoardSpec()
    board_in_grasp: PoseSpec
    path: tuple[WaypointSpec, ...]

    def __post_init__(self) -> None:
        if not 1.0 <= self.rate_hz <= 100.0:
            raise ValueError("rate_hz must be in [1, 100] (a camera's frame rate)")

    @property
    def duration_s(self) -> float:
        """Time of the last waypoint [s]."""
        return self.path[-1].t_s


def load_demo_spec(path: str | Path) -> DemoSpec:
    """Read and validate a demonstration file.

    Args:
        path: the YAML file.

    Returns:
        The spec.

    Raises:
        common.ConfigError: the file is missing or malformed, a key is unknown, the
            path has fewer than two waypoints, its times do not start at 0 and
            increase, or an orientation turns by half a turn or more from the
            first; the message gives the file and line.
    """
    path = Path(path)
    data = load_yaml(path, what="demonstration file")
    spec = parse_spec(DemoSpec, data, source=path, what="demonstration file")
    _check_path(spec, data, path)
    _check_names(spec, data, path)
    return spec


def _check_names(spec: DemoSpec, data: Any, source: Path) -> None:
    """The scene, object and robot the file names must exist (before recording)."""
    from world.robot.spec import load_robot_spec
    from world.scene.objects import load_object_spec
    from world.scene.spec import load_scene_spec

    loaders: tuple[tuple[str, Callable[[str], object]], ...] = (
        ("scene", load_scene_spec),
        ("object", load_object_spec),
        ("robot", load_robot_spec),
    )
    for key, loader in loaders:
        try:
            loader(getattr(spec, key))
        except CommonUnknownNameError as exc:
            raise ConfigError(
                f"{key}: unknown {exc.kind} {exc.name!r}",
                source=source,
                line=line_of(data, (key,)),
                choices=exc.available,
            ) from None
    physics_hz = 1.0 / load_scene_spec(spec.scene).physics.timestep_s
    if spec.rate_hz > physics_hz:
        raise ConfigError(
            f"rate_hz {spec.rate_hz:g} is above the physics rate {physics_hz:g} Hz "
            f"of scene {spec.scene!r}",
            source=source,
            line=line_of(data, ("rate_hz",)),
            fix="Lower rate_hz",
        )


def _check_path(spec: DemoSpec, data: Any, source: Path) -> None:
    if len(spec.path) < 2:
        raise ConfigError(
            f"the path has {len(spec.path)} waypoint(s); at least 2 are needed",
            source=source,
            line=line_of(data, ("path",)),
            fix="List the grasp frame's waypoints with their times t_s",
        )
    if spec.path[0].t_s != 0.0:
        raise ConfigError(
            f"the first waypoint is at t_s = {spec.path[0].t_s}, not 0",
            source=source,
            line=line_of(data, ("path", 0, "t_s")),
            fix="Start the path at t_s: 0.0",
        )
    first = Rotation.from_euler("xyz", spec.path[0].rpy_deg, degrees=True)
    for i, (before, after) in enumerate(zip(spec.path, spec.path[1:], strict=False)):
        if after.t_s <= before.t_s:
            raise ConfigError(
                f"waypoint {i + 1} at t_s = {after.t_s} is not after waypoint {i} "
                f"at t_s = {before.t_s}",
                source=source,
                line=line_of(data, ("path", i + 1, "t_s")),
                fix="Give the waypoints increasing times",
            )
    for i, w in enumerate(spec.path):
        turn = (
            first.inv() * Rotation.from_euler("xyz", w.rpy_deg, degrees=True)
        ).magnitude()
        if turn >= 0.9 * np.pi:
            raise ConfigError(
                f"waypoint {i} turns {np.degrees(turn):.0f} deg from the first; the "
                "path interpolates orientations within less than 162 deg of it",
                source=source,
                line=line_of(data, ("path", i, "rpy_deg")),
                fix="Keep the grasp orientation within about 160 deg of the start",
            )
