"""Injecting a trial's faults, in one place.

Every fault of :class:`executive.trial.request.Faults` is applied here: the pose
offset inside the perception all skills share (:class:`PerceptionFaults`, kept by
every perception a skill derives from it), the empty table as the placement the
simulation resets to. A raised table or an obstacle under the path is a scene file
(``extends:`` in ``configs/scenes``), not a fault.
"""

from __future__ import annotations

import dataclasses

from executive.trial.request import Faults
from skills.context import RobotHandles
from world.perception import PerceptionFaults
from world.scene.placement import ObjectPlacement

__all__ = ("faulty_placement", "faulty_robot")

#: Where an empty table's object goes: behind the robot, on the floor [m from the
#: table's near edge, negative is towards the robot and beyond].
_EMPTY_TABLE_X_M = -1.6


def faulty_placement(faults: Faults) -> ObjectPlacement | None:
    """The placement the faults force, or ``None`` to sample it from the seed.

    Args:
        faults: the trial's faults.
    """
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
    sensing = PerceptionFaults(pose_offset_m=faults.pose_offset_m)
    if not sensing.any:
        return robot
    return dataclasses.replace(robot, perception=robot.perception.with_faults(sensing))
