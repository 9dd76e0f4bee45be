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

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from world.robot.kinematics import HSRKinematics

__all__ = ("Clearance", "Obstacle", "RobotCollision", "box_obstacle")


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

    def clearances(
        self,
        positions: Mapping[str, float],
        obstacles: Sequence[Obstacle],
        *,
        skip: Iterable[str] = (),
    ) -> list[Clearance]:
        """Each robot geom's distance to each obstacle at ``positions``.

        Args:
            positions: joint positions by name (base, arm, head, gripper).
            obstacles: the perceived obstacles.
            skip: geoms not to check, as ``(geom, obstacle)`` pairs joined by
                ``"/"`` (``"hand_l_finger_pad/object"``) or a bare geom name.

        Returns:
            One clearance per checked pair.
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
        for k, obj in enumerate(self._geom.geometryObjects):
            if obj.name in skipped:
                continue
            placement = self._gdata.oMg[k]
            tf = coal.Transform3s(placement.rotation, placement.translation)
            for ob, ob_tf in targets:
                if f"{obj.name}/{ob.name}" in skipped:
                    continue
                result = coal.DistanceResult()
                distance = coal.distance(
                    obj.geometry, tf, ob.shape, ob_tf, request, result
                )
                out.append(Clearance(obj.name, ob.name, float(distance)))
        return out
