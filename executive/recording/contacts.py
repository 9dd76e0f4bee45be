"""The robot's contacts at one instant, with MuJoCo's contact forces, for the viewer.

:class:`ContactSorter` reads the active contacts of an ``mujoco.MjData`` and keeps
those that matter for failure analysis, in three kinds:

* ``robot_environment``: a robot geom against anything that is neither the robot nor
  the object (table, floor, obstacles): what the safety stop reacts to;
* ``robot_object``: a robot geom (a finger, say) against the object: the grasp;
* ``object_environment``: the object against the table, floor or an obstacle.

Contacts of the robot with itself are left out. Each force comes from
``mujoco.mj_contactForce`` (normal and friction, in the contact frame, whose first
axis is the normal from ``geom1`` to ``geom2``) and is given in the world frame as the
force *on* the robot's geom (on the object's for ``object_environment``). The data
is only read.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import mujoco
import numpy as np
from numpy.typing import NDArray

__all__ = ("CONTACT_KINDS", "ContactKind", "ContactSorter", "Contacts")

#: What touches what.
ContactKind = Literal["robot_environment", "robot_object", "object_environment"]
CONTACT_KINDS: tuple[ContactKind, ...] = (
    "robot_environment",
    "robot_object",
    "object_environment",
)
_ROBOT, _OBJECT, _ENVIRONMENT = 0, 1, 2


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Contacts:
    """Contacts of one kind at one instant.

    Attributes:
        kind: what touches what.
        positions_m: contact points (n, 3) in the world frame [m].
        forces_N: the contact force on the robot's (or the object's) geom,
            (n, 3) in the world frame [N].
        labels: ``"<geom> | <other geom>: <|force|> N"`` per contact.
    """

    kind: ContactKind
    positions_m: NDArray[np.float64]
    forces_N: NDArray[np.float64]
    labels: tuple[str, ...]


class ContactSorter:
    """Sorts a model's active contacts by kind.

    Args:
        model: the compiled model.
        robot_bodies: ids of the robot's bodies.
        object_bodies: ids of the object's bodies.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        *,
        robot_bodies: frozenset[int],
        object_bodies: frozenset[int],
    ) -> None:
        self._model = model
        body = np.asarray(model.geom_bodyid)
        side = np.full(model.ngeom, _ENVIRONMENT, dtype=np.int8)
        side[np.isin(body, list(object_bodies))] = _OBJECT
        side[np.isin(body, list(robot_bodies))] = _ROBOT
        self._side = side
        self._names = tuple(
            mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or f"geom_{g}"
            for g in range(model.ngeom)
        )

    def touches_environment(self, data: mujoco.MjData) -> bool:
        """Whether the robot touches anything but itself and the object (cheap).

        Args:
            data: the state (only read).
        """
        if not data.ncon:
            return False
        sides = np.sort(self._side[np.asarray(data.contact.geom)], axis=1)
        return bool(np.all(sides == (_ROBOT, _ENVIRONMENT), axis=1).any())

    def contacts(self, data: mujoco.MjData) -> dict[ContactKind, Contacts]:
        """Sort the active contacts by kind, with their forces.

        Args:
            data: the state (its contacts and constraint forces are read, not
                changed).

        Returns:
            One :class:`Contacts` per kind of :data:`CONTACT_KINDS` (possibly
            empty).
        """
        found: dict[ContactKind, list[tuple[int, int, int]]] = {
            kind: [] for kind in CONTACT_KINDS
        }
        for i, (g1, g2) in enumerate(np.asarray(data.contact.geom, dtype=int)):
            s1, s2 = int(self._side[g1]), int(self._side[g2])
            if s1 == s2:
                continue  # the robot with itself, or the environment with itself
            if _ROBOT in (s1, s2):
                ours_first = s1 == _ROBOT
                other = s2 if ours_first else s1
                kind: ContactKind = (
                    "robot_object" if other == _OBJECT else "robot_environment"
                )
            else:
                ours_first = s1 == _OBJECT
                kind = "object_environment"
            found[kind].append((i, g1, g2) if ours_first else (i, g2, g1))
        return {kind: self._forces(kind, data, rows) for kind, rows in found.items()}

    def _forces(
        self, kind: ContactKind, data: mujoco.MjData, rows: list[tuple[int, int, int]]
    ) -> Contacts:
        positions = np.zeros((len(rows), 3))
        forces = np.zeros((len(rows), 3))
        labels: list[str] = []
        wrench = np.zeros(6)
        for k, (i, ours, other) in enumerate(rows):
            contact = data.contact[i]
            mujoco.mj_contactForce(self._model, data, i, wrench)
            # Contact frame rows are its axes in the world; the force is geom1's on
            # geom2, so geom1 feels its opposite.
            on_second = contact.frame.reshape(3, 3).T @ wrench[:3]
            forces[k] = on_second if ours == int(contact.geom[1]) else -on_second
            positions[k] = contact.pos
            labels.append(
                f"{self._names[ours]} | {self._names[other]}: "
                f"{float(np.linalg.norm(forces[k])):.1f} N"
            )
        return Contacts(
            kind=kind, positions_m=positions, forces_N=forces, labels=tuple(labels)
        )
