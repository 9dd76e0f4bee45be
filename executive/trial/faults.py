"""Injecting a trial's faults, in one place.

Every fault of :class:`executive.trial.request.Faults` is applied here: the pose
offset inside the perception all skills share (:class:`PerceptionFaults`, kept by
every perception a skill derives from it), the empty table and the object set
aside as the placement the simulation resets to, and the pull on the held object
by :class:`ObjectPull`, the one run observer that writes to the simulation (an
external force on the object, as a person tugging at it would apply). A raised
table or an obstacle under the path is a scene file (``extends:`` in
``configs/scenes``), not a fault.
"""

from __future__ import annotations

import dataclasses

from executive.runner import RunObserver, RunResult, RunStart, TickRecord
from executive.trial.request import Faults
from skills.context import RobotHandles
from skills.failure import NODE_PATH_SEPARATOR
from world.perception import PerceptionFaults
from world.scene.placement import ObjectPlacement
from world.sim import Sim

__all__ = ("ObjectPull", "fault_observers", "faulty_placement", "faulty_robot")

#: Where a set-aside object stands: this far from the table's near edge [m].
_ASIDE_X_M = 0.15

#: Where an empty table's object goes: behind the robot, on the floor [m from the
#: table's near edge, negative is towards the robot and beyond].
_EMPTY_TABLE_X_M = -1.6


def faulty_placement(faults: Faults) -> ObjectPlacement | None:
    """The placement the faults force, or ``None`` to sample it from the seed.

    Args:
        faults: the trial's faults.
    """
    if faults.object_y_m is not None:
        return ObjectPlacement(
            x_from_near_edge_m=_ASIDE_X_M, y_m=faults.object_y_m, yaw_rad=0.0
        )
    if not faults.empty_table:
        return None
    return ObjectPlacement(x_from_near_edge_m=_EMPTY_TABLE_X_M, y_m=0.0, yaw_rad=0.0)


def faulty_robot(robot: RobotHandles, faults: Faults) -> RobotHandles:
    """The robot's handles with the faults in its sensing.

    Args:
        robot: the rig's handles.
        faults: the trial's faults.

    Returns:
        ``robot`` itself when no sensing fault is on, else handles whose shared
        perception carries the faults.
    """
    sensing = PerceptionFaults(
        pose_offset_m=faults.pose_offset_m,
        offset_detections=faults.pose_offset_detections,
    )
    if not sensing.any:
        return robot
    return dataclasses.replace(robot, perception=robot.perception.with_faults(sensing))


class ObjectPull:
    """Pull the object down once the robot starts to retreat with it (a slip).

    A run observer: ``faults.pull_delay_s`` after the tick on which a node named
    ``retreat`` first runs after a node named ``grasp`` ran, a downward force of
    ``faults.pull_N`` acts on the object's body (MuJoCo's ``xfrc_applied``) for
    ``faults.pull_s`` of sim time, then it is removed. (A pull while the hand
    lifts trips the wrist-force stop, 8 N on a moving goal, before the object
    leaves the fingers: a collision, not a slip; the fold to the carrying pose
    allows 45 N.) With ``faults.slippery`` < 1 the object's friction is scaled
    by it over the same window and then restored: the grip gives way under the
    object's own weight, which the wrist barely feels.

    Args:
        sim: the trial's simulation.
        faults: the trial's faults (``faults.pulls``).
    """

    def __init__(self, sim: Sim, faults: Faults) -> None:
        self._sim = sim
        self._force_N = faults.pull_N
        self._duration_s = faults.pull_s
        self._delay_s = faults.pull_delay_s
        self._retreat_s: float | None = None
        self._body = sim.index.body_id(sim.scene.object_body)
        self._slippery = faults.slippery
        self._geoms = [
            g for g in range(sim.model.ngeom) if sim.model.geom_bodyid[g] == self._body
        ]
        self._friction = sim.model.geom_friction[self._geoms].copy()
        self._priority = sim.model.geom_priority[self._geoms].copy()
        self._grasped = False
        self._started = False  # the fault acts once per run
        self._until_s: float | None = None

    def on_start(self, start: RunStart) -> None:
        """Nothing to do before the first tick."""

    def on_tick(self, record: TickRecord) -> None:
        """Start the pull at the retreat after a grasp; end it after pull_s."""
        tip = (record.tip or "").rsplit(NODE_PATH_SEPARATOR, 1)[-1]
        if self._until_s is not None and record.sim_time_s >= self._until_s - 1e-9:
            self._release()
            self._until_s = None
        if self._started:
            return
        if tip == "grasp":
            self._grasped = True
        elif tip == "retreat" and self._grasped and self._retreat_s is None:
            self._retreat_s = record.sim_time_s
        if (
            self._retreat_s is not None
            and record.sim_time_s >= self._retreat_s + self._delay_s - 1e-9
        ):
            self._sim.data.xfrc_applied[self._body, 2] = -self._force_N
            if self._slippery < 1.0:
                # MuJoCo takes the larger friction of two touching geoms unless
                # one has the higher priority: the object's then decides.
                self._sim.model.geom_priority[self._geoms] = 100
                self._sim.model.geom_friction[self._geoms] = (
                    self._friction * self._slippery
                )
            self._until_s = record.sim_time_s + self._duration_s
            self._started = True

    def on_finish(self, result: RunResult) -> None:
        """Remove any force still on and restore the friction."""
        self._release()

    def _release(self) -> None:
        self._sim.data.xfrc_applied[self._body] = 0.0
        self._sim.model.geom_friction[self._geoms] = self._friction
        self._sim.model.geom_priority[self._geoms] = self._priority


def fault_observers(sim: Sim, faults: Faults) -> list[RunObserver]:
    """The run observers that inject the trial's faults while it runs.

    Args:
        sim: the trial's simulation.
        faults: the trial's faults.
    """
    return [ObjectPull(sim, faults)] if faults.pulls else []
