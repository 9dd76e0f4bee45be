"""The compiled MuJoCo model's geoms as Rerun shapes: what the 3-D view draws.

:func:`model_shapes` reads every geom MuJoCo's viewer draws by default (groups 0 to
2) from an ``mujoco.MjModel`` into a :class:`GeomShape`: its body, its pose in the
body's frame, its size and colour. :func:`shape_archetype` turns one into the
Rerun archetype of its kind. Both are pure: the model is only read.

MuJoCo's geom sizes (``geom_size``) per type, and what they become:

=========  ===============================  ===================================
type       ``size``                          Rerun
=========  ===============================  ===================================
box        half extents (x, y, z)            ``Boxes3D(half_sizes)``
sphere     radius                            ``Ellipsoids3D`` (equal half sizes)
ellipsoid  half axes (x, y, z)               ``Ellipsoids3D(half_sizes)``
cylinder   radius, half length (along z)     ``Cylinders3D`` (centred)
capsule    radius, half length (along z)     ``Capsules3D`` (one end at -z)
plane      half extents (0: infinite)        a thin ``Boxes3D`` below z = 0
mesh       (the mesh's vertices and faces)   ``Mesh3D`` with vertex normals
=========  ===============================  ===================================

Height fields and SDF geoms are not drawn. A geom that collides but is (nearly)
invisible in MuJoCo (``rgba`` alpha below :data:`MIN_ALPHA`, e.g. a glass shelf)
is drawn see-through with its edges, so the analyst sees what the robot hit.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import mujoco
import numpy as np
import rerun as rr
from numpy.typing import NDArray

__all__ = ("MIN_ALPHA", "GeomKind", "GeomShape", "model_shapes", "shape_archetype")

#: The kinds of geom drawn.
GeomKind = Literal["box", "sphere", "ellipsoid", "cylinder", "capsule", "plane", "mesh"]

#: Geom groups MuJoCo's viewer shows by default (3 to 5 are hidden).
_VISIBLE_GROUPS = 3
#: A collidable geom more transparent than this is drawn see-through [0-1].
MIN_ALPHA = 0.25
#: Half extent of an infinite plane [m].
_INFINITE_PLANE_M = 5.0
#: Half thickness of a plane's box [m]; its top stays at the plane's z = 0.
_PLANE_HALF_THICKNESS_M = 0.001

_KINDS: dict[int, GeomKind] = {
    int(mujoco.mjtGeom.mjGEOM_BOX): "box",
    int(mujoco.mjtGeom.mjGEOM_SPHERE): "sphere",
    int(mujoco.mjtGeom.mjGEOM_ELLIPSOID): "ellipsoid",
    int(mujoco.mjtGeom.mjGEOM_CYLINDER): "cylinder",
    int(mujoco.mjtGeom.mjGEOM_CAPSULE): "capsule",
    int(mujoco.mjtGeom.mjGEOM_PLANE): "plane",
    int(mujoco.mjtGeom.mjGEOM_MESH): "mesh",
}


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class GeomShape:
    """One geom of the model, in its body's frame.

    Attributes:
        geom_id: the geom's id in the model.
        body_id: its body's id.
        body: the body's name (``body_<id>`` if unnamed; the world is ``world``).
        name: the geom's name (``geom_<id>`` if unnamed).
        kind: the geom type.
        size: MuJoCo's ``geom_size`` (3,) (see the module docstring).
        position_m: the geom's origin in the body frame (3,) [m].
        quaternion_xyzw: its orientation in the body frame (4,), ``xyzw``.
        rgba: colour, uint8 (4,).
        see_through: drawn transparent with edges (an invisible collider).
        vertices_m: a mesh's vertices in the geom frame (n, 3) [m], else empty.
        triangles: a mesh's faces (m, 3) (vertex indices), else empty.
    """

    geom_id: int
    body_id: int
    body: str
    name: str
    kind: GeomKind
    size: NDArray[np.float64]
    position_m: NDArray[np.float64]
    quaternion_xyzw: NDArray[np.float64]
    rgba: NDArray[np.uint8]
    see_through: bool
    vertices_m: NDArray[np.float64]
    triangles: NDArray[np.int32]


def _name(model: mujoco.MjModel, kind: mujoco.mjtObj, index: int, prefix: str) -> str:
    name = mujoco.mj_id2name(model, kind, index)
    return name if name else f"{prefix}_{index}"


def _rgba(model: mujoco.MjModel, geom: int) -> NDArray[np.float64]:
    material = int(model.geom_matid[geom])
    rgba = model.mat_rgba[material] if material >= 0 else model.geom_rgba[geom]
    return np.asarray(rgba, dtype=np.float64).copy()


def _mesh(
    model: mujoco.MjModel, geom: int
) -> tuple[NDArray[np.float64], NDArray[np.int32]]:
    mesh = int(model.geom_dataid[geom])
    v0, nv = int(model.mesh_vertadr[mesh]), int(model.mesh_vertnum[mesh])
    f0, nf = int(model.mesh_faceadr[mesh]), int(model.mesh_facenum[mesh])
    vertices = np.asarray(model.mesh_vert[v0 : v0 + nv], dtype=np.float64).copy()
    faces = np.asarray(model.mesh_face[f0 : f0 + nf], dtype=np.int32).copy()
    return vertices, faces


def model_shapes(model: mujoco.MjModel) -> tuple[GeomShape, ...]:
    """Every geom MuJoCo draws by default, in geom order.

    Args:
        model: the compiled model (read only).

    Returns:
        One shape per geom of groups 0 to 2 of a drawable type.
    """
    shapes: list[GeomShape] = []
    empty_vertices = np.zeros((0, 3), dtype=np.float64)
    empty_faces = np.zeros((0, 3), dtype=np.int32)
    for geom in range(model.ngeom):
        kind = _KINDS.get(int(model.geom_type[geom]))
        if kind is None or int(model.geom_group[geom]) >= _VISIBLE_GROUPS:
            continue
        body = int(model.geom_bodyid[geom])
        rgba = _rgba(model, geom)
        collides = bool(model.geom_contype[geom] or model.geom_conaffinity[geom])
        see_through = collides and rgba[3] < MIN_ALPHA
        if see_through:
            rgba[3] = MIN_ALPHA
        w, x, y, z = (float(q) for q in model.geom_quat[geom])
        vertices, faces = (
            _mesh(model, geom) if kind == "mesh" else (empty_vertices, empty_faces)
        )
        shapes.append(
            GeomShape(
                geom_id=geom,
                body_id=body,
                body=_name(model, mujoco.mjtObj.mjOBJ_BODY, body, "body"),
                name=_name(model, mujoco.mjtObj.mjOBJ_GEOM, geom, "geom"),
                kind=kind,
                size=np.asarray(model.geom_size[geom], dtype=np.float64).copy(),
                position_m=np.asarray(model.geom_pos[geom], dtype=np.float64).copy(),
                quaternion_xyzw=np.array([x, y, z, w]),
                rgba=np.clip(np.round(rgba * 255.0), 0, 255).astype(np.uint8),
                see_through=see_through,
                vertices_m=vertices,
                triangles=faces,
            )
        )
    return tuple(shapes)


def _vertex_normals(
    vertices: NDArray[np.float64], triangles: NDArray[np.int32]
) -> NDArray[np.float64]:
    """Area-weighted vertex normals (n, 3), so the viewer can light the mesh."""
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    face = np.cross(b - a, c - a)
    normals = np.zeros_like(vertices)
    for k in range(3):
        np.add.at(normals, triangles[:, k], face)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    unit: NDArray[np.float64] = np.divide(
        normals, length, out=np.zeros_like(normals), where=length > 0
    )
    return unit


def shape_archetype(shape: GeomShape) -> rr.AsComponents:
    """The Rerun archetype that draws one geom at its geom frame's origin.

    Args:
        shape: the geom.

    Returns:
        A ``Boxes3D``, ``Ellipsoids3D``, ``Cylinders3D``, ``Capsules3D`` or
        ``Mesh3D``, in the geom's colour.
    """
    fill = (
        rr.components.FillMode.TransparentFillMajorWireframe
        if shape.see_through
        else rr.components.FillMode.Solid
    )
    colors = [shape.rgba]
    s = shape.size
    if shape.kind == "box":
        return rr.Boxes3D(half_sizes=[s], colors=colors, fill_mode=fill)
    if shape.kind == "plane":
        half = [
            s[0] if s[0] > 0 else _INFINITE_PLANE_M,
            s[1] if s[1] > 0 else _INFINITE_PLANE_M,
            _PLANE_HALF_THICKNESS_M,
        ]
        return rr.Boxes3D(
            half_sizes=[half],
            centers=[[0.0, 0.0, -_PLANE_HALF_THICKNESS_M]],
            colors=colors,
            fill_mode=fill,
        )
    if shape.kind == "sphere":
        return rr.Ellipsoids3D(half_sizes=[[s[0]] * 3], colors=colors, fill_mode=fill)
    if shape.kind == "ellipsoid":
        return rr.Ellipsoids3D(half_sizes=[s], colors=colors, fill_mode=fill)
    if shape.kind == "cylinder":
        return rr.Cylinders3D(
            lengths=[2.0 * s[1]], radii=[s[0]], colors=colors, fill_mode=fill
        )
    if shape.kind == "capsule":
        # Rerun's capsule runs from its origin along +z; MuJoCo's is centred.
        return rr.Capsules3D(
            lengths=[2.0 * s[1]],
            radii=[s[0]],
            translations=[[0.0, 0.0, -s[1]]],
            colors=colors,
            fill_mode=fill,
        )
    return rr.Mesh3D(
        vertex_positions=shape.vertices_m,
        triangle_indices=shape.triangles,
        vertex_normals=_vertex_normals(shape.vertices_m, shape.triangles),
        albedo_factor=shape.rgba,
    )
