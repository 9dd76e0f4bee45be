"""Grasp approaches: how the hand comes to an object, one file each.

An approach (``configs/approaches/<name>.yaml``) names

* its grasp **orientation**: ``sideways`` (the paper's: palm forward, fingers
  closing horizontally), ``top_down`` (palm down) or ``angled`` (the approach
  axis tilted down from the horizontal by ``pitch_deg``);
* **when** it applies: the surface class, the object's perceived height, and its
  width across the fingers against ``max_width_m`` (below the 0.137 m opening);
* its **primitives** from the library, per surface class (``high``, ``low`` or
  ``any``);
* its **offset**: the primitive ends this far back along the approach axis, and a
  straight move covers the rest;
* its **grasp-point rule**: ``visible_centroid`` (eq. 8), ``box_centre`` (the box
  fitted to the visible points), ``top_face`` (the box's centre, ``depth_m`` below
  its top) or ``rim`` (the box's near rim, ``depth_m`` below its top: for objects
  wider than the opening, such as a bowl);
* its **wrist-yaw rule**: ``fixed`` (the base's heading) or ``box_yaw`` (fingers
  closing across the box's short side).

:func:`applicable` filters the approaches by what perception saw;
:func:`grasp_rotation` and :func:`grasp_point` turn an approach and a detection
into the hand's pose. Everything here is from the robot's senses: the detection's
box, centroid and surface.
"""

from __future__ import annotations

import enum
import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from common import SPEC_CONFIG, configs_dir, load_yaml, parse_spec
from common.errors import ConfigError, UnknownNameError
from world.perception import Detection
from world.rotations import rotation_z

__all__ = (
    "SIDEWAYS_GRASP_IN_BASE",
    "Applicability",
    "ApproachSpec",
    "GraspPointRule",
    "InsertRule",
    "Orientation",
    "WristYawRule",
    "applicable",
    "available_approaches",
    "grasp_point",
    "grasp_rotation",
    "load_approach",
    "load_approaches",
    "sideways_orientation",
    "width_across_fingers",
)

#: The sideways grasp in the base frame: the palm's approach axis (z) points
#: forward (+x), its x axis up, its y axis to the right (fingers close sideways).
SIDEWAYS_GRASP_IN_BASE: NDArray[np.float64] = np.array(
    [[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]]
)
SIDEWAYS_GRASP_IN_BASE.setflags(write=False)

Metres = Annotated[float, Field(ge=0.0, le=2.0)]


def sideways_orientation(base_yaw_rad: float) -> NDArray[np.float64]:
    """The sideways grasp orientation in the world for a base heading, (3, 3).

    The paper's fixed grasp, and the one ``grasp`` and ``place`` use without a plan.
    """
    return np.asarray(rotation_z(base_yaw_rad) @ SIDEWAYS_GRASP_IN_BASE)


class Orientation(enum.StrEnum):
    """The hand's orientation at the grasp."""

    SIDEWAYS = "sideways"
    TOP_DOWN = "top_down"
    ANGLED = "angled"


class GraspPointRule(enum.StrEnum):
    """Where on the perceived object the grasp point goes."""

    VISIBLE_CENTROID = "visible_centroid"
    BOX_CENTRE = "box_centre"
    TOP_FACE = "top_face"
    RIM = "rim"


class InsertRule(enum.StrEnum):
    """Which way the straight move in goes, from the approach point to the grasp."""

    APPROACH = "approach"
    VERTICAL = "vertical"


class WristYawRule(enum.StrEnum):
    """How the hand turns about the vertical."""

    FIXED = "fixed"
    BOX_YAW = "box_yaw"


class Surface(enum.StrEnum):
    """The surface classes an approach can be limited to."""

    ANY = "any"
    HIGH = "high"
    LOW = "low"


@dataclass(frozen=True, slots=True, kw_only=True)
class Applicability:
    """When an approach applies, from what perception saw.

    Attributes:
        surface: ``any``, ``high`` or ``low`` (the robot file's
            ``low_surface_below_m``).
        min_height_m: the object is at least this high [m].
        max_height_m: ... and at most this high [m].
        max_width_m: its width across the fingers is at most this [m] (the
            opening is 0.137 m; the fingers need some room).
        min_width_m: ... and its side along the finger axis at least this [m]
            (a rim grasp, or the near wall, is for objects wider than the opening).
    """

    __pydantic_config__ = SPEC_CONFIG
    surface: Surface = Surface.ANY
    min_height_m: Metres = 0.0
    max_height_m: Metres = 2.0
    max_width_m: Metres = 2.0
    min_width_m: Metres = 0.0


@dataclass(frozen=True, slots=True, kw_only=True)
class ApproachSpec:
    """One grasp approach (``configs/approaches/<name>.yaml``).

    Attributes:
        name: the approach's name (the file's stem).
        description: what it is for.
        orientation: ``sideways``, ``top_down`` or ``angled``.
        pitch_deg: the approach axis's tilt below the horizontal [deg]: needed for
            ``angled``; for ``top_down`` 90 unless given (60-90: the palm tilted
            forward from straight down); sideways is 0.
        when: when it applies.
        primitives: the library's primitive per surface class (``high``, ``low``,
            ``any``).
        offset_m: the primitive ends this far back from the grasp point, along the
            approach axis (``insert: approach``) or straight above it
            (``insert: vertical``) [m]; a straight move covers the rest.
        insert: the straight move in's direction: ``approach`` (along the
            approach axis) or ``vertical`` (straight down: a palm-down hand
            turned to the box's yaw would otherwise move sideways to the base,
            which the arm alone cannot do while it holds the orientation).
        grasp_point: the grasp-point rule.
        depth_m: for ``top_face`` and ``rim``, how far below the top the fingers
            close [m].
        wrist_yaw: the wrist-yaw rule.
        min_height_above_table_m: the grasp point stays at least this far above the
            detected table top [m].
        max_depth_m: the grasp point lies at most this far behind the fitted box's
            near face, along the approach axis [m]; unset: no limit. The palm is
            6.5 cm behind the grasp point (the finger pads' middle), so the box
            centre of an object deeper than ~13 cm along the approach would put
            the palm into it.
        pregrasp_back_m: the computed pregrasp puts the hand this far behind the
            approach point, horizontally towards the robot [m] ...
        pregrasp_up_m: ... and this far above it [m].
        pregrasp: hand-written configurations of the robot file per surface class
            (``high``, ``low``, ``any``), used only when no pregrasp is computed
            for the approach and the target.
    """

    __pydantic_config__ = SPEC_CONFIG
    name: str
    description: str = ""
    orientation: Orientation
    pitch_deg: Annotated[float, Field(ge=0.0, le=90.0)] | None = None
    when: Applicability = field(default_factory=Applicability)
    primitives: Mapping[Surface, str]
    offset_m: Annotated[float, Field(gt=0.0, le=0.5)] = 0.10
    insert: InsertRule = InsertRule.APPROACH
    grasp_point: GraspPointRule = GraspPointRule.VISIBLE_CENTROID
    depth_m: Metres = 0.02
    wrist_yaw: WristYawRule = WristYawRule.FIXED
    min_height_above_table_m: Metres = 0.0
    max_depth_m: Annotated[float, Field(gt=0.0, le=0.2)] | None = None
    pregrasp_back_m: Metres = 0.14
    pregrasp_up_m: Metres = 0.07
    pregrasp: Mapping[Surface, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        """Check the pieces fit together."""
        if not self.primitives:
            raise ValueError("primitives: name at least one (high, low or any)")
        pitch = self.pitch_deg
        if self.orientation is Orientation.ANGLED and not (
            pitch is not None and 0.0 < pitch < 90.0
        ):
            raise ValueError("pitch_deg: an angled approach needs 0 < pitch_deg < 90")
        if (
            self.orientation is Orientation.TOP_DOWN
            and pitch is not None
            and pitch < 60
        ):
            raise ValueError(
                "pitch_deg: a top-down approach needs 60 <= pitch_deg <= 90"
            )
        if self.orientation is Orientation.SIDEWAYS and pitch not in (None, 0.0):
            raise ValueError("pitch_deg: a sideways approach is level (0 or unset)")
        if self.when.min_height_m > self.when.max_height_m:
            raise ValueError("when: min_height_m is above max_height_m")
        if self.when.min_width_m > self.when.max_width_m:
            raise ValueError("when: min_width_m is above max_width_m")

    @property
    def pitch_rad(self) -> float:
        """The approach axis's tilt below the horizontal [rad]."""
        if self.orientation is Orientation.SIDEWAYS:
            return 0.0
        if self.pitch_deg is None:
            return math.pi / 2.0  # top-down; angled always has one
        return math.radians(self.pitch_deg)

    def primitive_for(self, surface: str) -> str | None:
        """The primitive for a surface class, or ``None``."""
        return _by_surface(self.primitives, surface)

    def pregrasp_for(self, surface: str) -> str | None:
        """The hand-written fallback pregrasp for a surface class, or ``None``."""
        return _by_surface(self.pregrasp, surface)


def _by_surface(names: Mapping[Surface, str], surface: str) -> str | None:
    by_surface = {str(k): v for k, v in names.items()}
    return by_surface.get(surface, by_surface.get(Surface.ANY.value))


def approaches_dir() -> Path:
    """``configs/approaches``."""
    return configs_dir() / "approaches"


def available_approaches() -> tuple[str, ...]:
    """The names of the shipped approaches, sorted."""
    return tuple(sorted(p.stem for p in approaches_dir().glob("*.yaml")))


def load_approach(name_or_path: str | Path) -> ApproachSpec:
    """Load an approach by name (``configs/approaches/<name>.yaml``) or path.

    Raises:
        UnknownNameError: no approach of that name (the message lists them).
        common.ConfigError: the file is malformed (file, line, allowed keys), or its
            ``name`` differs from the file's stem.
    """
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        path = approaches_dir() / f"{name_or_path}.yaml"
        if not path.is_file():
            raise UnknownNameError(
                "approach", str(name_or_path), available_approaches()
            )
    try:
        stat = path.stat()
    except OSError:
        stat = None  # load_yaml reports the missing or unreadable file
    if stat is None:
        return _parse_approach(path, path, 0, 0)
    # Every trial builds its tree, and each plan_grasp node loads its approaches:
    # parsed once per file version (its size and modification time) per process.
    return _parse_approach(path, path.resolve(), stat.st_mtime_ns, stat.st_size)


@functools.lru_cache(maxsize=64)
def _parse_approach(
    path: Path, resolved: Path, mtime_ns: int, size: int
) -> ApproachSpec:
    del resolved, mtime_ns, size  # the cache key: a changed file is read again
    data = load_yaml(path, what="approach file")
    spec = parse_spec(ApproachSpec, data, source=path, what="approach file")
    if spec.name != path.stem:
        raise ConfigError(
            f"name: {spec.name!r} differs from the file's name {path.stem!r}",
            source=path,
        )
    return spec


def load_approaches(names: Sequence[str] | None = None) -> tuple[ApproachSpec, ...]:
    """The named approaches in order (default: every shipped one, by name)."""
    return tuple(
        load_approach(n) for n in (available_approaches() if names is None else names)
    )


def width_across_fingers(
    spec: ApproachSpec, detection: Detection, base_yaw_rad: float
) -> float:
    """The object's perceived width between the fingers for this approach [m].

    The fingers close along the hand's y axis: across the base's heading for a
    fixed wrist yaw, across the box's short side for ``box_yaw``. Closing squares
    a box up against the pads, so with a fixed yaw the width is the box's side
    nearer the finger axis (the short side for a box facing the robot within 45
    degrees, the long side for one turned across).
    """
    if spec.grasp_point is GraspPointRule.RIM:
        return 0.0  # the fingers close on the rim's wall, not across the object
    return _along_finger_axis(spec, detection, base_yaw_rad)


def _along_finger_axis(
    spec: ApproachSpec, detection: Detection, base_yaw_rad: float
) -> float:
    """The fitted box's side along the hand's finger axis [m]."""
    long_m, short_m = float(detection.box.size_m[0]), float(detection.box.size_m[1])
    if spec.wrist_yaw is WristYawRule.BOX_YAW:
        return short_m
    delta = math.remainder(float(detection.box.yaw_rad) - base_yaw_rad, math.pi)
    return short_m if abs(delta) <= math.pi / 4.0 else long_m


def applicable(
    approaches: Sequence[ApproachSpec],
    detection: Detection,
    surface: str,
    base_yaw_rad: float,
) -> tuple[tuple[ApproachSpec, ...], dict[str, str]]:
    """The approaches that apply to what was seen, and why each other does not.

    Returns:
        ``(applicable, reasons)``: the approaches in their given order, and for each
        one left out, the reason (for the blackboard and the record).
    """
    height = float(detection.box.size_m[2])
    kept: list[ApproachSpec] = []
    reasons: dict[str, str] = {}
    for spec in approaches:
        when = spec.when
        width = width_across_fingers(spec, detection, base_yaw_rad)
        # The object's side along the finger axis (for a rim grasp too, whose
        # fingers close on the wall): a minimum width is about what the open
        # hand meets, not the object's longest side.
        span = _along_finger_axis(spec, detection, base_yaw_rad)
        if when.surface is not Surface.ANY and when.surface.value != surface:
            reasons[spec.name] = f"for {when.surface.value} surfaces, this is {surface}"
        elif spec.primitive_for(surface) is None:
            reasons[spec.name] = f"no primitive for a {surface} surface"
        elif not when.min_height_m <= height <= when.max_height_m:
            reasons[spec.name] = (
                f"object {height * 100:.1f} cm high, needs "
                f"{when.min_height_m * 100:.1f}-{when.max_height_m * 100:.1f} cm"
            )
        elif width > when.max_width_m:
            reasons[spec.name] = (
                f"{width * 100:.1f} cm across the fingers, at most "
                f"{when.max_width_m * 100:.1f} cm"
            )
        elif span < when.min_width_m:
            reasons[spec.name] = (
                f"{span * 100:.1f} cm across the fingers, needs at least "
                f"{when.min_width_m * 100:.1f} cm"
            )
        else:
            kept.append(spec)
    return tuple(kept), reasons


def _wrist_yaw(spec: ApproachSpec, detection: Detection, base_yaw_rad: float) -> float:
    if spec.wrist_yaw is WristYawRule.FIXED:
        return base_yaw_rad
    # Fingers (the hand's y axis) across the short side: the hand's yaw equals the
    # box's long-side yaw, up to a half turn; take the one nearest the heading.
    yaw = float(detection.box.yaw_rad)
    delta = math.remainder(yaw - base_yaw_rad, math.pi)
    return base_yaw_rad + delta


def grasp_rotation(
    spec: ApproachSpec, detection: Detection, base_yaw_rad: float
) -> NDArray[np.float64]:
    """The grasp frame's rotation in the world for this approach, (3, 3).

    The sideways frame (:data:`SIDEWAYS_GRASP_IN_BASE`) is tilted about the hand's
    finger axis by the approach's pitch (the approach axis goes down), then turned
    about the vertical to the wrist yaw.
    """
    pitch = spec.pitch_rad
    c, s = math.cos(pitch), math.sin(pitch)
    tilt = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    return np.asarray(
        rotation_z(_wrist_yaw(spec, detection, base_yaw_rad))
        @ tilt
        @ SIDEWAYS_GRASP_IN_BASE
    )


def grasp_point(
    spec: ApproachSpec,
    detection: Detection,
    base_position_world: NDArray[np.float64],
    approach_axis_world: NDArray[np.float64],
) -> NDArray[np.float64]:
    """The grasp point for this approach, (3,) in the world [m].

    Args:
        spec: the approach.
        detection: what perception saw.
        base_position_world: the base's position, (2,) or (3,) [m]: a rim grasp
            takes the rim on the robot's side.
        approach_axis_world: the direction the hand moves in along the approach,
            (3,): ``max_depth_m`` is measured along its horizontal part.
    """
    box = detection.box
    top = detection.table_height_m + float(box.size_m[2])
    rule = spec.grasp_point
    if rule is GraspPointRule.VISIBLE_CENTROID:
        point = np.array(detection.centroid_world, dtype=np.float64)
    elif rule is GraspPointRule.BOX_CENTRE:
        point = np.array(box.center_world, dtype=np.float64)
    elif rule is GraspPointRule.TOP_FACE:
        point = np.array([box.center_world[0], box.center_world[1], top - spec.depth_m])
    else:  # RIM: the near rim, half the box's short side from its centre
        towards = np.asarray(base_position_world, dtype=np.float64)[:2] - np.asarray(
            box.center_world[:2]
        )
        distance = float(np.linalg.norm(towards))
        unit = towards / distance if distance > 1e-9 else np.zeros(2)
        radius = 0.5 * float(box.size_m[1])
        xy = np.asarray(box.center_world[:2]) + radius * unit
        point = np.array([xy[0], xy[1], top - spec.depth_m])
    point[2] = max(point[2], detection.table_height_m + spec.min_height_above_table_m)
    if spec.max_depth_m is not None:
        point = _within_depth(point, detection, approach_axis_world, spec.max_depth_m)
    return point


def _within_depth(
    point: NDArray[np.float64],
    detection: Detection,
    axis_world: NDArray[np.float64],
    max_depth_m: float,
) -> NDArray[np.float64]:
    """``point`` moved back along the axis to within ``max_depth_m`` of the box.

    The depth is measured horizontally, from the fitted box's near face.
    """
    axis = np.array([axis_world[0], axis_world[1]], dtype=np.float64)
    norm = float(np.linalg.norm(axis))
    if norm < 1e-9:
        return point  # a straight-down approach has no depth into the box
    unit = axis / norm
    box = detection.box
    yaw = float(box.yaw_rad)
    # The box's half extent along the axis: its two horizontal sides projected.
    half = 0.5 * (
        float(box.size_m[0]) * abs(unit[0] * math.cos(yaw) + unit[1] * math.sin(yaw))
        + float(box.size_m[1]) * abs(-unit[0] * math.sin(yaw) + unit[1] * math.cos(yaw))
    )
    centre = np.asarray(box.center_world[:2], dtype=np.float64)
    depth = float((point[:2] - centre) @ unit) + half
    if depth <= max_depth_m:
        return point
    moved = point.copy()
    moved[:2] -= (depth - max_depth_m) * unit
    return moved
