"""Object shapes expanded into MuJoCo primitives: pure geometry, no MuJoCo calls.

Every shape becomes a tuple of :class:`Primitive` in the object frame (z up, origin
on the vertical axis at the bottom). Open shells (cups, the bowl, the mug body, the
duct-tape ring) are rings of thin boxes, so fingers and rims interact as they would
with the real thin walls; the floor of a cup is a thin cylinder.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from world.scene.objects import CupShape, MugShape, PartSpec, ShapeSpec, TubeShape

__all__ = ("Primitive", "expand_shape", "lowest_point_m", "primitive_volume_m3")

PrimitiveType = Literal["box", "cylinder", "sphere"]


@dataclass(frozen=True, slots=True, kw_only=True)
class Primitive:
    """One MuJoCo primitive geom in the object frame.

    Attributes:
        type: geom type.
        size: MuJoCo size: box half extents (3); cylinder (radius, half height);
            sphere (radius,) [m].
        pos: centre [m], shape (3,).
        quat: orientation (w, x, y, z).
    """

    type: PrimitiveType
    size: tuple[float, ...]
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)


def expand_shape(shape: ShapeSpec) -> tuple[Primitive, ...]:
    """Turn a shape spec into primitives.

    Args:
        shape: the object's shape.

    Returns:
        The primitives, base shape first, then ``extra_parts``.
    """
    parts: list[Primitive]
    if shape.box is not None:
        hx, hy, hz = (0.5 * s for s in shape.box.size_m)
        parts = [Primitive(type="box", size=(hx, hy, hz), pos=(0.0, 0.0, hz))]
    elif shape.cylinder is not None:
        r, hh = 0.5 * shape.cylinder.diameter_m, 0.5 * shape.cylinder.height_m
        parts = [Primitive(type="cylinder", size=(r, hh), pos=(0.0, 0.0, hh))]
    elif shape.sphere is not None:
        r = 0.5 * shape.sphere.diameter_m
        parts = [Primitive(type="sphere", size=(r,), pos=(0.0, 0.0, r))]
    elif shape.tube is not None:
        parts = _tube(shape.tube)
    elif shape.cup is not None:
        parts = _cup(shape.cup)
    elif shape.bowl is not None:
        parts = _cup(shape.bowl)
    elif shape.mug is not None:
        parts = _mug(shape.mug)
    else:  # pragma: no cover - ShapeSpec guarantees one base shape
        raise AssertionError("ShapeSpec without a base shape")
    parts.extend(_part(p) for p in shape.extra_parts)
    return tuple(parts)


def primitive_volume_m3(p: Primitive) -> float:
    """Volume of a primitive [m^3]."""
    if p.type == "box":
        return 8.0 * p.size[0] * p.size[1] * p.size[2]
    if p.type == "cylinder":
        return math.pi * p.size[0] ** 2 * 2.0 * p.size[1]
    return 4.0 / 3.0 * math.pi * p.size[0] ** 3


def lowest_point_m(parts: tuple[Primitive, ...]) -> float:
    """Lowest z of the primitives in the object frame [m] (exact for boxes)."""
    low = math.inf
    for p in parts:
        rot = _quat_to_mat(p.quat)
        if p.type == "box":
            depth = float(np.abs(rot[2, :]) @ np.asarray(p.size))
        elif p.type == "cylinder":
            axis_z = abs(rot[2, 2])
            depth = p.size[1] * axis_z + p.size[0] * math.sqrt(max(0.0, 1 - axis_z**2))
        else:
            depth = p.size[0]
        low = min(low, p.pos[2] - depth)
    return low


def _ring(
    *,
    segments: int,
    radius_bottom: float,
    radius_top: float,
    z_bottom: float,
    z_top: float,
    thickness: float,
) -> list[Primitive]:
    """Wall boxes of a (possibly flared) ring: outer radius from bottom to top."""
    rise = z_top - z_bottom
    flare = math.atan2(radius_top - radius_bottom, rise)  # outward lean [rad]
    slant = rise / math.cos(flare)
    r_mid_outer = 0.5 * (radius_bottom + radius_top)
    r_centre = r_mid_outer - 0.5 * thickness * math.cos(flare)
    half_tangential = r_mid_outer * math.tan(math.pi / segments)
    parts = []
    for i in range(segments):
        yaw = 2.0 * math.pi * i / segments
        # Box axes: x radial, y tangential, z along the slant. Lean = rotation
        # about the box y axis by +flare (tips the top outwards).
        q_yaw = (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))
        q_lean = (math.cos(flare / 2), 0.0, math.sin(flare / 2), 0.0)
        parts.append(
            Primitive(
                type="box",
                size=(0.5 * thickness, half_tangential, 0.5 * slant),
                pos=(
                    r_centre * math.cos(yaw),
                    r_centre * math.sin(yaw),
                    0.5 * (z_bottom + z_top),
                ),
                quat=_quat_mul(q_yaw, q_lean),
            )
        )
    return parts


def _tube(t: TubeShape) -> list[Primitive]:
    r_out, r_in = 0.5 * t.outer_diameter_m, 0.5 * t.inner_diameter_m
    return _ring(
        segments=t.segments,
        radius_bottom=r_out,
        radius_top=r_out,
        z_bottom=0.0,
        z_top=t.height_m,
        thickness=r_out - r_in,
    )


def _cup(c: CupShape) -> list[Primitive]:
    floor_r = 0.5 * c.base_diameter_m
    t = c.wall_thickness_m
    floor = Primitive(type="cylinder", size=(floor_r, 0.5 * t), pos=(0.0, 0.0, 0.5 * t))
    wall = _ring(
        segments=c.segments,
        radius_bottom=floor_r,
        radius_top=0.5 * c.rim_diameter_m,
        z_bottom=t,
        z_top=c.height_m,
        thickness=t,
    )
    return [floor, *wall]


def _mug(m: MugShape) -> list[Primitive]:
    r = 0.5 * m.body_diameter_m
    t = m.wall_thickness_m
    body = _cup(
        CupShape(
            rim_diameter_m=m.body_diameter_m,
            base_diameter_m=m.body_diameter_m,
            height_m=m.height_m,
            wall_thickness_m=t,
            segments=m.segments,
        )
    )
    z_mid = 0.5 * m.height_m
    half_h = 0.5 * m.handle_height_m
    reach = m.handle_width_m
    bar_x = r + 0.5 * reach  # centre of the horizontal bars
    handle = [
        Primitive(type="box", size=(0.5 * reach, 0.5 * t, 0.5 * t),
                  pos=(bar_x, 0.0, z_mid + half_h - 0.5 * t)),
        Primitive(type="box", size=(0.5 * reach, 0.5 * t, 0.5 * t),
                  pos=(bar_x, 0.0, z_mid - half_h + 0.5 * t)),
        Primitive(type="box", size=(0.5 * t, 0.5 * t, half_h),
                  pos=(r + reach - 0.5 * t, 0.0, z_mid)),
    ]  # fmt: skip
    return [*body, *handle]


def _part(p: PartSpec) -> Primitive:
    if p.type == "box":
        return Primitive(type="box", size=tuple(0.5 * s for s in p.size_m), pos=p.pos_m)
    if p.type == "cylinder":
        return Primitive(
            type="cylinder", size=(0.5 * p.size_m[0], 0.5 * p.size_m[1]), pos=p.pos_m
        )
    return Primitive(type="sphere", size=(0.5 * p.size_m[0],), pos=p.pos_m)


def _quat_mul(
    a: tuple[float, float, float, float], b: tuple[float, float, float, float]
) -> tuple[float, float, float, float]:
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def _quat_to_mat(q: tuple[float, float, float, float]) -> np.ndarray:
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
