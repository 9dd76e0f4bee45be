"""``Referee``: ground truth about a trial, for judging it and nothing else.

The referee sees what the robot cannot: the object's true pose, who touches what,
and the largest contact force between the robot and the table during the trial (it
observes every physics step as a Sim controller). Skills and perception must never
hold a referee; only the executive's trial judging reads it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from world.robot.names import CAMERA_NAME, ROBOT_ROOT
from world.sim import Sim

__all__ = ("ObjectContacts", "ObjectState", "Referee", "RefereeReport")

#: An object rests on a surface when its lowest point is within this of the top
#: [m] (and it stands over the top).
_ON_SURFACE_TOL_M = 0.02


@dataclass(frozen=True, slots=True, kw_only=True)
class ObjectContacts:
    """What the object touches right now.

    Attributes:
        table: the table top or legs.
        left_finger, right_finger: each finger of the gripper.
        robot: any robot link (fingers included).
    """

    table: bool
    left_finger: bool
    right_finger: bool
    robot: bool


@dataclass(frozen=True, slots=True, kw_only=True)
class RefereeReport:
    """The referee's verdict at one instant.

    Attributes:
        time_s: sim time [s].
        object_held: in contact with both fingers and not with the table.
        object_height_m: the object's lowest point above the table top [m].
        object_position_m: the object body's position (3,) [m].
        max_robot_table_force_N: largest robot-table contact force since reset [N].
        max_robot_environment_force_N: same against table, floor and obstacles [N].
    """

    time_s: float
    object_held: bool
    object_height_m: float
    object_position_m: NDArray[np.float64]
    max_robot_table_force_N: float
    max_robot_environment_force_N: float


@dataclass(frozen=True, slots=True, kw_only=True)
class ObjectState:
    """Where one object of the scene is now (ground truth).

    Attributes:
        body: the object's body.
        position_m: its body position (3,) [m].
        up_z: the z component of its up axis (1: upright).
        surface: the surface it rests on (its lowest point within 2 cm of the
            top, over the top), ``"floor"`` below 2 cm, else ``None`` (held, or
            on another object).
        touches_robot: any robot link touches it.
    """

    body: str
    position_m: tuple[float, float, float]
    up_z: float
    surface: str | None
    touches_robot: bool


class Referee:
    """Ground truth of one Sim; registers itself to observe every physics step.

    Args:
        sim: the Sim to judge.
        period_s: observation period [s]; default the robot's control period
            (``driver_period_s``, 10 ms). Observing every 5 ms physics step instead
            changes a measured impact peak by about 1 % (docs/world.md) and costs
            about 10 % more wall time; pass ``sim.timestep_s`` for that.
    """

    def __init__(self, sim: Sim, *, period_s: float | None = None) -> None:
        self._sim = sim
        default = sim.scene.robot.driver_period_s
        self._period_s = default if period_s is None else period_s
        ix = sim.index
        names = sim.scene.sensors
        self._body = ix.body_id(sim.scene.object_body)
        self._geoms = np.array(
            [
                g
                for g in range(sim.model.ngeom)
                if sim.model.geom_bodyid[g] == self._body
            ]
        )
        self._table = ix.sensor_slice(names.object_table)
        self._left = ix.sensor_slice(names.object_left_finger)
        self._right = ix.sensor_slice(names.object_right_finger)
        self._robot = ix.sensor_slice(names.object_robot)
        # First force component of each net-force contact sensor (after "found").
        self._robot_table = ix.sensor_slice(names.robot_table).start + 1
        others = [names.robot_floor, *names.robot_obstacles, *names.robot_furniture]
        self._robot_env = [ix.sensor_slice(n).start + 1 for n in others]
        self._base = ix.sensor_slice(names.base_environment).start + 1
        self._env_at = np.array(self._robot_env, dtype=np.intp)
        # The robot-table, robot-environment and base force maxima [N].
        self._maxima = np.zeros(3)
        self._sensordata = sim.data.sensordata  # one MjData for the Sim's life
        # Imported here: numba takes a while to import, and only a process that
        # runs the simulation needs it.
        from world import _referee_kernel

        self._observe = _referee_kernel.observe
        self._contact_forces = _referee_kernel.contact_forces
        scene = sim.scene
        self._surfaces = scene.scene.surfaces()
        self._object_bodies = (
            scene.object_body,
            *(o.body for o in scene.room_objects),
        )
        self._geoms_by_body = {
            name: np.array(
                [
                    g
                    for g in range(sim.model.ngeom)
                    if sim.model.geom_bodyid[g] == ix.body_id(name)
                ]
            )
            for name in self._object_bodies
        }
        self._robot_bodies = frozenset(ix.subtree_body_ids(ROBOT_ROOT))
        self.reset()
        sim.add_controller(self)
        sim.add_reset_hook(self.reset)

    @property
    def period_s(self) -> float:
        """Observation period [s]."""
        return self._period_s

    def reset(self) -> None:
        """Forget the force maxima (called after every Sim reset)."""
        self._maxima[:] = 0.0
        self._base_contacts = 0
        self._base_touching = False
        self._first_base_contact_s: float | None = None
        d = self._sim.data
        self._start_z = {
            name: float(d.xpos[self._sim.index.body_id(name)][2])
            for name in self._object_bodies
        }

    def update(self, time_s: float) -> None:
        """Record the contact forces of this step."""
        touching = self._observe(
            self._sensordata, self._robot_table, self._env_at, self._base, self._maxima
        )
        if touching and not self._base_touching:
            self._base_contacts += 1
            if self._first_base_contact_s is None:
                self._first_base_contact_s = time_s
        self._base_touching = bool(touching)

    def _forces(self) -> tuple[float, float]:
        """Robot-table and largest robot-environment net contact force now [N]."""
        table, env = self._contact_forces(
            self._sensordata, self._robot_table, self._env_at
        )
        return float(table), float(env)

    def robot_environment_force_N(self) -> float:
        """The largest robot contact force against table, floor or obstacles now [N].

        MuJoCo's contact forces (a net-force sensor per piece of furniture),
        ground truth: the robot itself senses only its wrist, joints and bumper.
        """
        return self._forces()[1]

    # ------------------------------------------------------------- verdicts
    @property
    def max_robot_table_force_N(self) -> float:
        """Largest net robot-table contact force seen since the reset [N]."""
        return float(self._maxima[0])

    @property
    def max_robot_environment_force_N(self) -> float:
        """Largest robot contact force against table, floor or obstacles [N]."""
        return float(self._maxima[1])

    @property
    def base_contacts(self) -> int:
        """Times the base's own geoms came into contact with anything [-].

        The HSR's base touches nothing in normal use (its wheels are not
        simulated): each contact is a navigation collision.
        """
        return self._base_contacts

    @property
    def max_base_contact_force_N(self) -> float:
        """Largest net contact force on the base's own geoms since the reset [N]."""
        return float(self._maxima[2])

    @property
    def first_base_contact_s(self) -> float | None:
        """Sim time of the first base contact, or ``None``."""
        return self._first_base_contact_s

    @property
    def has_room_objects(self) -> bool:
        """Whether the scene has more objects than the trial's."""
        return len(self._object_bodies) > 1

    def start_height_m(self, body: str) -> float:
        """The object's body height at the last reset [m]."""
        return self._start_z.get(body, 0.0)

    def objects(self) -> tuple[ObjectState, ...]:
        """Every object of the scene (the trial's first), where it is now."""
        return tuple(self._object_state(b) for b in self._object_bodies)

    def _object_state(self, body: str) -> ObjectState:
        d = self._sim.data
        b = self._sim.index.body_id(body)
        position = d.xpos[b]
        low = self._lowest_point_z(self._geoms_by_body[body])
        surface: str | None = None
        if low < _ON_SURFACE_TOL_M:
            surface = "floor"
        else:
            for name, frame in self._surfaces.items():
                if abs(low - frame.top_height_m) < _ON_SURFACE_TOL_M and (
                    frame.contains_xy(position[:2])
                ):
                    surface = name
                    break
        touches = False
        geoms = set(self._geoms_by_body[body].tolist())
        model = self._sim.model
        for k in range(d.ncon):
            c = d.contact[k]
            if c.geom1 in geoms or c.geom2 in geoms:
                other = c.geom2 if c.geom1 in geoms else c.geom1
                if int(model.geom_bodyid[other]) in self._robot_bodies:
                    touches = True
                    break
        if touches:
            surface = None  # held or pushed: it does not rest on its own
        return ObjectState(
            body=body,
            position_m=(float(position[0]), float(position[1]), float(position[2])),
            up_z=float(d.xmat[b][8]),
            surface=surface,
            touches_robot=touches,
        )

    def object_pose(self) -> NDArray[np.float64]:
        """``T_world_object`` of the object's body (origin at its bottom), (4, 4)."""
        d = self._sim.data
        T = np.eye(4)
        T[:3, :3] = d.xmat[self._body].reshape(3, 3)
        T[:3, 3] = d.xpos[self._body]
        return T

    def object_position_m(self) -> NDArray[np.float64]:
        """The object body's position (3,) [m]."""
        return np.array(self._sim.data.xpos[self._body], dtype=np.float64)

    def object_height_m(self) -> float:
        """Height of the object's lowest point above the table top [m]."""
        return self._lowest_point_z() - self._sim.scene.table_top_z_m

    def object_contacts(self) -> ObjectContacts:
        """Who touches the object."""
        s = self._sim.data.sensordata
        return ObjectContacts(
            table=bool(s[self._table][0] > 0),
            left_finger=bool(s[self._left][0] > 0),
            right_finger=bool(s[self._right][0] > 0),
            robot=bool(s[self._robot][0] > 0),
        )

    def object_held(self) -> bool:
        """True when both fingers touch the object and the table does not."""
        c = self.object_contacts()
        return c.left_finger and c.right_finger and not c.table

    def report(self) -> RefereeReport:
        """Everything above at once."""
        return RefereeReport(
            time_s=self._sim.time_s,
            object_held=self.object_held(),
            object_height_m=self.object_height_m(),
            object_position_m=self.object_position_m(),
            max_robot_table_force_N=float(self._maxima[0]),
            max_robot_environment_force_N=float(self._maxima[1]),
        )

    def object_mask(self, width: int = 640, height: int = 480) -> NDArray[np.bool_]:
        """Pixels of the object in the head camera's current view, (height, width).

        Rendered from segmentation, so it is exact (occlusion included).
        """
        seg = self._sim.render(
            CAMERA_NAME, width=width, height=height, segmentation=True
        )
        is_geom = seg[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM)
        return np.asarray(is_geom & np.isin(seg[..., 0], self._geoms))

    def _lowest_point_z(self, geoms: NDArray[np.intp] | None = None) -> float:
        m, d = self._sim.model, self._sim.data
        low = math.inf
        for g in self._geoms if geoms is None else geoms:
            R = d.geom_xmat[g].reshape(3, 3)
            size = m.geom_size[g]
            kind = m.geom_type[g]
            if kind == mujoco.mjtGeom.mjGEOM_BOX:
                depth = float(np.abs(R[2, :]) @ size)
            elif kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
                c = abs(float(R[2, 2]))
                depth = size[1] * c + size[0] * math.sqrt(max(0.0, 1.0 - c * c))
            else:  # sphere
                depth = float(size[0])
            low = min(low, float(d.geom_xpos[g][2]) - depth)
        return low
