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

from world.robot.names import CAMERA_NAME
from world.sim import Sim

__all__ = ("ObjectContacts", "Referee", "RefereeReport")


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
        others = [names.robot_floor, *names.robot_obstacles]
        self._robot_env = [ix.sensor_slice(n).start + 1 for n in others]
        self.reset()
        sim.add_controller(self)
        sim.add_reset_hook(self.reset)

    @property
    def period_s(self) -> float:
        """Observation period [s]."""
        return self._period_s

    def reset(self) -> None:
        """Forget the force maxima (called after every Sim reset)."""
        self._max_table = 0.0
        self._max_env = 0.0

    def update(self, time_s: float) -> None:
        """Record the contact forces of this step."""
        del time_s
        table, env = self._forces()
        self._max_table = max(self._max_table, table)
        self._max_env = max(self._max_env, env)

    def _forces(self) -> tuple[float, float]:
        """Robot-table and largest robot-environment net contact force now [N]."""
        s = self._sim.data.sensordata
        i = self._robot_table
        table = math.sqrt(s[i] * s[i] + s[i + 1] * s[i + 1] + s[i + 2] * s[i + 2])
        env = table
        for i in self._robot_env:
            env = max(
                env, math.sqrt(s[i] * s[i] + s[i + 1] * s[i + 1] + s[i + 2] * s[i + 2])
            )
        return table, env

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
        return self._max_table

    @property
    def max_robot_environment_force_N(self) -> float:
        """Largest robot contact force against table, floor or obstacles [N]."""
        return self._max_env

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
            max_robot_table_force_N=self._max_table,
            max_robot_environment_force_N=self._max_env,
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

    def _lowest_point_z(self) -> float:
        m, d = self._sim.model, self._sim.data
        low = math.inf
        for g in self._geoms:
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
