"""Object files (``configs/objects/<name>.yaml``) as frozen specs.

An object is one rigid body: a shape made of primitive parts, a mass, a surface
friction and a colour. The shapes that matter for grasping are kept: a mug has its
handle, a bowl and cups are open shells, duct tape is a ring. Shapes are described in
the object's own frame: z up as it stands on a table, origin on the vertical axis at
the bottom.

Write exactly one of ``box``, ``cylinder``, ``sphere``, ``tube``, ``cup``, ``mug``,
``bowl`` under ``shape``; ``extra_parts`` adds primitives to it (the e-stop's button).
An optional ``softness`` makes the surface compliant (the sponge, the stress ball):
the body stays rigid, its contacts give like a spring (docs/world.md, soft objects).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field

from common import SPEC_CONFIG, configs_dir, load_yaml, parse_spec
from world.errors import UnknownNameError

__all__ = (
    "BoxShape",
    "CupShape",
    "CylinderShape",
    "MugShape",
    "ObjectPlacementSpec",
    "ObjectSpec",
    "PartSpec",
    "ShapeSpec",
    "SoftnessSpec",
    "SphereShape",
    "TubeShape",
    "available_objects",
    "load_object_spec",
)


#: A length of an object [m]: positive, at most 2 m (the gripper opens 0.137 m).
_Size = Annotated[float, Field(gt=0.0, le=2.0)]
#: Boxes around a ring or a cup's wall: at least 6, at most 128 (each is a geom).
_Segments = Annotated[int, Field(ge=6, le=128)]
#: A colour channel in [0, 1].
_Channel = Annotated[float, Field(ge=0.0, le=1.0)]


@dataclass(frozen=True, slots=True, kw_only=True)
class BoxShape:
    """A box. Attributes: size_m: full extents (x, y, z) [m]."""

    __pydantic_config__ = SPEC_CONFIG
    size_m: tuple[_Size, _Size, _Size]


@dataclass(frozen=True, slots=True, kw_only=True)
class CylinderShape:
    """A solid cylinder, axis vertical. Attributes: diameter_m, height_m [m]."""

    __pydantic_config__ = SPEC_CONFIG
    diameter_m: _Size
    height_m: _Size


@dataclass(frozen=True, slots=True, kw_only=True)
class SphereShape:
    """A solid sphere. Attributes: diameter_m [m]."""

    __pydantic_config__ = SPEC_CONFIG
    diameter_m: _Size


@dataclass(frozen=True, slots=True, kw_only=True)
class TubeShape:
    """A ring (hollow cylinder) lying flat, made of ``segments`` wall boxes.

    Attributes:
        outer_diameter_m, inner_diameter_m, height_m: [m].
        segments: number of wall boxes around the ring.
    """

    __pydantic_config__ = SPEC_CONFIG
    outer_diameter_m: _Size
    inner_diameter_m: _Size
    height_m: _Size
    segments: _Segments = 12

    def __post_init__(self) -> None:
        if self.inner_diameter_m >= self.outer_diameter_m:
            raise ValueError("inner_diameter_m must be below outer_diameter_m")


@dataclass(frozen=True, slots=True, kw_only=True)
class CupShape:
    """An open, thin-walled shell with a floor: a cup or a bowl.

    The wall is a truncated cone from ``base_diameter_m`` (bottom) to
    ``rim_diameter_m`` (top), made of ``segments`` boxes.

    Attributes:
        rim_diameter_m, base_diameter_m, height_m: outer dimensions [m].
        wall_thickness_m: wall and floor thickness [m].
        segments: number of wall boxes.
    """

    __pydantic_config__ = SPEC_CONFIG
    rim_diameter_m: _Size
    base_diameter_m: _Size
    height_m: _Size
    wall_thickness_m: _Size = 0.004
    segments: _Segments = 12

    def __post_init__(self) -> None:
        if 2.0 * self.wall_thickness_m >= min(self.rim_diameter_m, self.height_m):
            raise ValueError("wall_thickness_m is too large for the cup")


@dataclass(frozen=True, slots=True, kw_only=True)
class MugShape:
    """A straight mug (an open cylinder shell with a floor) with a handle at +x.

    Attributes:
        body_diameter_m, height_m: outer body dimensions [m].
        handle_width_m: how far the handle stands out of the body [m].
        handle_height_m: vertical extent of the handle [m].
        wall_thickness_m: wall, floor and handle bar thickness [m].
        segments: number of wall boxes.
    """

    __pydantic_config__ = SPEC_CONFIG
    body_diameter_m: _Size
    height_m: _Size
    handle_width_m: _Size
    handle_height_m: _Size
    wall_thickness_m: _Size = 0.005
    segments: _Segments = 12

    def __post_init__(self) -> None:
        if self.handle_height_m > self.height_m:
            raise ValueError("handle_height_m must not exceed height_m")


@dataclass(frozen=True, slots=True, kw_only=True)
class PartSpec:
    """One extra primitive in the object frame.

    Attributes:
        type: primitive type.
        size_m: box full extents (x, y, z); cylinder (diameter, height); sphere
            (diameter,) [m].
        pos_m: centre in the object frame [m].
    """

    __pydantic_config__ = SPEC_CONFIG
    type: Literal["box", "cylinder", "sphere"]
    size_m: tuple[_Size, ...]
    pos_m: tuple[
        Annotated[float, Field(ge=-2.0, le=2.0)],
        Annotated[float, Field(ge=-2.0, le=2.0)],
        Annotated[float, Field(ge=-2.0, le=2.0)],
    ]

    def __post_init__(self) -> None:
        expected = {"box": 3, "cylinder": 2, "sphere": 1}[self.type]
        if len(self.size_m) != expected or min(self.size_m) <= 0.0:
            raise ValueError(
                f"a {self.type} part needs {expected} positive size_m values"
            )


@dataclass(frozen=True, slots=True, kw_only=True)
class ShapeSpec:
    """Exactly one base shape, plus optional extra parts."""

    __pydantic_config__ = SPEC_CONFIG
    box: BoxShape | None = None
    cylinder: CylinderShape | None = None
    sphere: SphereShape | None = None
    tube: TubeShape | None = None
    cup: CupShape | None = None
    mug: MugShape | None = None
    bowl: CupShape | None = None
    extra_parts: tuple[PartSpec, ...] = ()

    def __post_init__(self) -> None:
        given = [k for k in _SHAPE_KINDS if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(
                f"give exactly one of {', '.join(_SHAPE_KINDS)} (got {given or 'none'})"
            )

    @property
    def kind(self) -> str:
        """The base shape's name (``box``, ``mug``, ...)."""
        return next(k for k in _SHAPE_KINDS if getattr(self, k) is not None)


_SHAPE_KINDS = ("box", "cylinder", "sphere", "tube", "cup", "mug", "bowl")


@dataclass(frozen=True, slots=True, kw_only=True)
class SoftnessSpec:
    """A compliant surface: each contact of the object acts as a spring-damper.

    MuJoCo makes one contact point where a sphere touches a face, and four (the
    corners of the overlap, plus shallow ones deeper in) where a flat face presses
    on a flat face, which share the force; the stiffness is that of one point. It is
    exact against static geoms (the table); against a finger the finger's own
    inverse mass adds a little give (2-10 %, docs/world.md).

    Attributes:
        stiffness_N_per_m: normal force per metre of penetration at one contact
            point [N/m]: 10 N on a single point with 2000 N/m sinks it 5 mm.
        damping_ratio: damping of the penetration's motion relative to critical
            [-]; 1 settles without rebound.
    """

    __pydantic_config__ = SPEC_CONFIG
    stiffness_N_per_m: Annotated[float, Field(ge=10.0, le=1.0e5)]
    damping_ratio: Annotated[float, Field(ge=0.2, le=5.0)] = 1.0


@dataclass(frozen=True, slots=True, kw_only=True)
class ObjectPlacementSpec:
    """How the object is placed on a table at reset.

    Attributes:
        yaw_deg: yaw range sampled uniformly [deg], in the table frame (0: the
            object's x axis points away from the robot's side of the table).
    """

    __pydantic_config__ = SPEC_CONFIG
    yaw_deg: tuple[float, float] = (-180.0, 180.0)

    def __post_init__(self) -> None:
        if self.yaw_deg[0] > self.yaw_deg[1]:
            raise ValueError("yaw_deg must be (low, high) with low <= high")


@dataclass(frozen=True, slots=True, kw_only=True)
class ObjectSpec:
    """One graspable object.

    Attributes:
        name: object id (the file stem, e.g. ``mug``).
        description: what it is and where the numbers come from.
        mass_kg: total mass [kg], spread over the parts by volume.
        rgba: colour (red, green, blue, alpha in [0, 1]).
        friction: sliding [-], torsional [m] and rolling [m] friction of its surface
            against the table and the finger pads.
        condim: contact dimensionality (4: sliding + torsion; 6: also rolling).
        shape: the geometry.
        placement: the yaw range used when it is placed.
        softness: a compliant surface (``None``: as stiff as MuJoCo allows, like
            every rigid object).
    """

    __pydantic_config__ = SPEC_CONFIG
    name: str
    description: str = ""
    mass_kg: Annotated[float, Field(gt=0.0, le=50.0)]
    rgba: tuple[_Channel, _Channel, _Channel, _Channel]
    friction: tuple[
        Annotated[float, Field(gt=0.0, le=10.0)],
        Annotated[float, Field(ge=0.0, le=1.0)],
        Annotated[float, Field(ge=0.0, le=1.0)],
    ] = (0.7, 0.01, 0.0001)
    condim: Literal[3, 4, 6] = 4
    shape: ShapeSpec
    placement: ObjectPlacementSpec = ObjectPlacementSpec()
    softness: SoftnessSpec | None = None

    def __post_init__(self) -> None:
        if self.mass_kg <= 0.0:
            raise ValueError("mass_kg must be positive")
        if not all(0.0 <= c <= 1.0 for c in self.rgba):
            raise ValueError("rgba values must lie in [0, 1]")
        if self.friction[0] <= 0.0 or min(self.friction) < 0.0:
            raise ValueError(
                "friction must be (sliding > 0, torsional >= 0, roll >= 0)"
            )


def available_objects() -> tuple[str, ...]:
    """Names of the object files in ``configs/objects/``."""
    return tuple(sorted(p.stem for p in (configs_dir() / "objects").glob("*.yaml")))


def load_object_spec(name_or_path: str | Path) -> ObjectSpec:
    """Load an object file by name (``configs/objects/<name>.yaml``) or path.

    Args:
        name_or_path: an object name or a path to a YAML file.

    Returns:
        The validated spec.

    Raises:
        UnknownNameError: no object of that name (the message lists them all).
        common.ConfigError: the file is malformed (file, line, allowed keys).
    """
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        path = configs_dir() / "objects" / f"{name_or_path}.yaml"
        if not path.is_file():
            raise UnknownNameError("object", str(name_or_path), available_objects())
    data = load_yaml(path, what="object file")
    return parse_spec(ObjectSpec, data, source=path, what="object file")
