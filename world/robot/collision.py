"""The robot's own collision geometry, posed at any configuration, against obstacles.

The robot knows its own shape: the collision geoms of its model (the base disc and
column, the torso, head, arm links, wrist, palm and fingers), read by Pinocchio
from the same robot file as :class:`world.robot.kinematics.HSRKinematics`, and
placed at a configuration by forward kinematics. :meth:`RobotCollision.clearances`
gives, for each robot geom, its distance to each obstacle (coal, the collision
library Pinocchio ships with; negative when they overlap). The obstacles are what
the caller perceived: nothing here reads the simulated world, so a planner in
``skills`` may use it without ground truth.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from world.robot.kinematics import HSRKinematics

__all__ = (
    "BROAD_PHASE_SLACK_M",
    "Clearance",
    "Obstacle",
    "RobotCollision",
    "box_obstacle",
)

#: The broad phase leaves a pair out only when its lower bound is this far past
#: the caller's bound [m], far more than coal's distance tolerance.
BROAD_PHASE_SLACK_M = 1e-3


@dataclass(frozen=True, slots=True)
class Obstacle:
    """A perceived obstacle: a name, a coal shape and its pose in the world.

    Attributes:
        name: what it is (``table``, ``object``), for messages.
        shape: the coal collision geometry.
        rotation: its orientation in the world, (3, 3).
        translation: its position in the world, (3,) [m].
    """

    name: str
    shape: coal.CollisionGeometry
    rotation: NDArray[np.float64]
    translation: NDArray[np.float64]


def box_obstacle(
    name: str,
    centre_world: NDArray[np.float64],
    size_m: NDArray[np.float64],
    yaw_rad: float = 0.0,
) -> Obstacle:
    """A box standing upright, yawed about the vertical.

    Args:
        name: its name.
        centre_world: its centre, (3,) [m].
        size_m: its full extents (x, y, z in its own frame), (3,) [m].
        yaw_rad: its yaw [rad].
    """
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    rotation = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    sx, sy, sz = (float(v) for v in size_m)
    return Obstacle(
        name=name,
        shape=coal.Box(sx, sy, sz),
        rotation=rotation,
        translation=np.asarray(centre_world, dtype=np.float64),
    )


@dataclass(frozen=True, slots=True)
class Clearance:
    """The distance between one robot geom and one obstacle [m] (< 0: overlap)."""

    geom: str
    obstacle: str
    distance_m: float


class RobotCollision:
    """The robot's collision geoms on its kinematic model.

    Args:
        kinematics: the robot's kinematic model (its file gives the geoms).
    """

    def __init__(self, kinematics: HSRKinematics) -> None:
        self._kin = kinematics
        self._model = kinematics.model
        self._data = self._model.createData()
        self._geom = pin.buildGeomFromMJCF(
            self._model, str(kinematics.mjcf), pin.GeometryType.COLLISION
        )
        self._gdata = pin.GeometryData(self._geom)
        self.geom_names: tuple[str, ...] = tuple(
            o.name for o in self._geom.geometryObjects
        )
        # Each geom's bounding sphere in its own frame (its local box's centre and
        # half diagonal), for the lower bounds of clearances(..., above=...).
        spheres = [_bounding_sphere(o.geometry) for o in self._geom.geometryObjects]
        self._centres = np.array([centre for centre, _ in spheres])
        self._radii = np.array([radius for _, radius in spheres])

    def clearances(
        self,
        positions: Mapping[str, float],
        obstacles: Sequence[Obstacle],
        *,
        skip: Iterable[str] = (),
        above: Mapping[str, float] | None = None,
    ) -> list[Clearance]:
        """Each robot geom's distance to each obstacle at ``positions``.

        Args:
            positions: joint positions by name (base, arm, head, gripper).
            obstacles: the perceived obstacles.
            skip: geoms not to check, as ``(geom, obstacle)`` pairs joined by
                ``"/"`` (``"hand_l_finger_pad/object"``) or a bare geom name.
            above: a broad phase: by obstacle name, a distance [m] beyond which
                a pair is of no interest. A pair whose bounding-sphere lower bound
                is more than :data:`BROAD_PHASE_SLACK_M` past it is left out, so
                every pair nearer than the bound is in the list with the exact
                distance it would have without ``above`` (the same coal call).

        Returns:
            One clearance per checked pair, in geom order, then obstacle order.
        """
        skipped = set(skip)
        q = self._kin.configuration(positions)
        pin.forwardKinematics(self._model, self._data, q)
        pin.updateGeometryPlacements(
            self._model, self._data, self._geom, self._gdata, q
        )
        request = coal.DistanceRequest()
        out: list[Clearance] = []
        targets = [
            (ob, coal.Transform3s(ob.rotation, ob.translation)) for ob in obstacles
        ]
        placements = [(p.rotation, p.translation) for p in self._gdata.oMg]
        # The broad phase, all pairs at once: lower bounds (geoms x obstacles).
        nearer: NDArray[np.bool_] | None = None
        if above is not None:
            bounds = np.array(
                [above.get(ob.name, math.inf) + BROAD_PHASE_SLACK_M for ob in obstacles]
            )
            nearer = self._lower_bounds(placements, obstacles) <= bounds
        for k, obj in enumerate(self._geom.geometryObjects):
            if obj.name in skipped:
                continue
            rotation, translation = placements[k]
            tf: coal.Transform3s | None = None
            for j, (ob, ob_tf) in enumerate(targets):
                if nearer is not None and not nearer[k, j]:
                    continue
                if f"{obj.name}/{ob.name}" in skipped:
                    continue
                if tf is None:
                    tf = coal.Transform3s(rotation, translation)
                result = coal.DistanceResult()
                distance = coal.distance(
                    obj.geometry, tf, ob.shape, ob_tf, request, result
                )
                out.append(Clearance(obj.name, ob.name, float(distance)))
        return out

    def _lower_bounds(
        self,
        placements: Sequence[tuple[NDArray[np.float64], NDArray[np.float64]]],
        obstacles: Sequence[Obstacle],
    ) -> NDArray[np.float64]:
        """Lower bounds on each geom's distance to each obstacle, (geoms, obstacles).

        Each geom's bounding sphere against the obstacle's box (or its bounding
        sphere, for another shape): the sphere's centre's distance to the box,
        less the radius.
        """
        rotations = np.array([r for r, _ in placements])
        translations = np.array([t for _, t in placements])
        centres = np.einsum("kij,kj->ki", rotations, self._centres) + translations
        bounds = np.empty((len(placements), len(obstacles)))
        for j, ob in enumerate(obstacles):
            box = _box_frame(ob)
            if box.half is None:
                gap = np.linalg.norm(centres - box.centre, axis=1)
                bounds[:, j] = gap - self._radii - box.radius
                continue
            local = (centres - box.centre) @ box.rotation  # R^T (c - t), row-wise
            outside = np.maximum(np.abs(local) - box.half, 0.0)
            bounds[:, j] = np.sqrt(np.sum(outside * outside, axis=1)) - self._radii
        return bounds


def _bounding_sphere(
    geometry: coal.CollisionGeometry,
) -> tuple[NDArray[np.float64], float]:
    """The centre (its own frame) and radius of a sphere around ``geometry``."""
    geometry.computeLocalAABB()
    box = geometry.aabb_local
    low, high = np.asarray(box.min_), np.asarray(box.max_)
    return 0.5 * (low + high), 0.5 * float(np.linalg.norm(high - low))


@dataclass(frozen=True, slots=True)
class _BoxFrame:
    """An obstacle for the lower bounds: a box's frame and half extents, or a sphere."""

    rotation: NDArray[np.float64]
    centre: NDArray[np.float64]
    half: NDArray[np.float64] | None  # None: a sphere of radius ``radius``
    radius: float


def _box_frame(obstacle: Obstacle) -> _BoxFrame:
    shape = obstacle.shape
    if isinstance(shape, coal.Box):
        return _BoxFrame(
            obstacle.rotation, obstacle.translation, np.asarray(shape.halfSide), 0.0
        )
    centre, radius = _bounding_sphere(shape)
    return _BoxFrame(
        obstacle.rotation,
        obstacle.rotation @ centre + obstacle.translation,
        None,
        radius,
    )
