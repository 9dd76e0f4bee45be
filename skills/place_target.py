"""``place_target``: where to put the held object down, from where it was picked.

The place point is the pick-up point moved by an offset in the base frame (to the
side on the same table, say), at the same height, so the object, held as it was
picked up, is set down with its bottom on the surface. Before writing it, the
skill checks in the RGB-D frame the object was detected in that the object's
footprint moved to the place point lies on free surface: every point seen there
is on the supporting plane (not beyond the table's edge, where the floor is seen,
and not on another object). What was seen on the object's own footprint at the
pick-up point counts as free: it will have been taken away (so the object can be
put back where it was).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from numpy.typing import NDArray
from py_trees.common import Status

from common import SPEC_CONFIG
from skills.context import RobotHandles, SkillContext
from skills.failure import FailureReason
from skills.keys import PLACE_TARGET, TARGET_POSE
from skills.skill import Skill
from skills.target import Target
from world import RGBDFrame
from world.perception import OrientedBox, Plane, point_cloud
from world.rotations import rotation_z

__all__ = ("PlaceTarget", "PlaceTargetParams", "footprint_problem")

#: Grid step of the free-surface check [px]: thousands of points on the
#: footprint at the working distance, a quarter of the cost of every pixel.
_CHECK_STRIDE = 2


@dataclass(frozen=True, slots=True, kw_only=True)
class PlaceTargetParams:
    """Parameters of ``place_target``.

    Attributes:
        offset_m: (forward, left) offset from the pick-up point in the base frame
            [m].
        margin_m: the checked footprint is the object's perceived one grown by
            this on every side [m].
        surface_tolerance_m: a point within this of the supporting plane is on
            the surface [m] (perception's plane inlier distance is 8 mm).
        min_free_fraction: this share of the points seen on the footprint must
            be on the surface [-].
        min_points: fewest points seen on the footprint to judge it [-].
    """

    __pydantic_config__ = SPEC_CONFIG
    offset_m: tuple[float, float] = (0.0, -0.15)
    margin_m: float = 0.01
    surface_tolerance_m: float = 0.01
    min_free_fraction: float = 0.95
    min_points: int = 30

    def __post_init__(self) -> None:
        """Validate ranges."""
        if not np.all(np.isfinite(self.offset_m)):
            raise ValueError("offset_m must be finite")
        if self.margin_m < 0.0 or self.surface_tolerance_m <= 0.0:
            raise ValueError("need margin_m >= 0 and surface_tolerance_m > 0")
        if not 0.0 < self.min_free_fraction <= 1.0 or self.min_points < 1:
            raise ValueError("need 0 < min_free_fraction <= 1 and min_points >= 1")


def _in_footprint(
    xy: NDArray[np.float64], box: OrientedBox, margin_m: float
) -> NDArray[np.bool_]:
    """Which points (n, 2) lie on the box's footprint grown by ``margin_m``."""
    c, s = np.cos(box.yaw_rad), np.sin(box.yaw_rad)
    d = xy - box.center_world[:2]
    along = d[:, 0] * c + d[:, 1] * s
    across = -d[:, 0] * s + d[:, 1] * c
    return np.asarray(
        (np.abs(along) <= 0.5 * box.size_m[0] + margin_m)
        & (np.abs(across) <= 0.5 * box.size_m[1] + margin_m)
    )


def footprint_problem(
    frame: RGBDFrame,
    plane: Plane,
    footprint: OrientedBox,
    picked: OrientedBox,
    params: PlaceTargetParams,
) -> str | None:
    """Whether a footprint lies on free supporting surface in a frame.

    Args:
        frame: the RGB-D frame the picked object was detected in.
        plane: the supporting plane found in it.
        footprint: the object's box moved to the place.
        picked: the object's box where it was picked up (left out).
        params: tolerances.

    Returns:
        ``None`` when the footprint is free surface, else what was seen there.
    """
    cloud = point_cloud(frame, stride=_CHECK_STRIDE)
    points = cloud.points_world[cloud.valid]
    xy = points[:, :2]
    on = _in_footprint(xy, footprint, params.margin_m)
    # What was seen on the picked object's own footprint was the object, which
    # will have been taken away: that part of the place is free surface.
    taken = on & _in_footprint(xy, picked, params.margin_m)
    seen = int(np.count_nonzero(on))
    if seen < params.min_points:
        return (
            f"only {seen} points seen on the place (need {params.min_points}): "
            "it is out of view or hidden"
        )
    height = plane.signed_distance(points[on])
    free_points = (np.abs(height) <= params.surface_tolerance_m) | taken[on]
    free = float(np.mean(free_points))
    if free < params.min_free_fraction:
        below = float(np.mean(height < -params.surface_tolerance_m))
        what = "below the surface (off its edge)" if below > 0.5 else "off the surface"
        return (
            f"only {free:.0%} of the place is free surface; most of the rest is {what}"
        )
    return None


class PlaceTarget(Skill[PlaceTargetParams]):
    """Write the place target (one tick, never RUNNING).

    Fails with ``unreachable`` when the place is not free surface in the frame
    the object was detected in (off the table, or taken by something else).
    """

    Params = PlaceTargetParams
    INPUTS = MappingProxyType({"picked": TARGET_POSE})
    OUTPUTS = MappingProxyType({"target": PLACE_TARGET})

    def on_setup(self, context: SkillContext) -> None:
        """Take the robot (for the base heading)."""
        self._robot: RobotHandles = context.require_robot(self.name)

    def update(self) -> Status:
        """Compute, check and write the place target."""
        picked = self.read("picked", Target)
        yaw = self._robot.hsr.base_pose().yaw_rad
        shift = rotation_z(yaw)[:2, :2] @ np.asarray(self.params.offset_m)
        position = np.array(picked.position_world)
        position[:2] += shift
        edge = None
        if picked.near_edge_world is not None:
            edge = np.array(picked.near_edge_world)
            edge[:2] += shift
        checked = "unchecked: no detection frame"
        if picked.detection is not None and picked.frame is not None:
            box = picked.detection.box
            center = np.array(box.center_world)
            center[:2] += shift
            moved = OrientedBox(
                center_world=center, size_m=np.array(box.size_m), yaw_rad=box.yaw_rad
            )
            problem = footprint_problem(
                picked.frame, picked.detection.plane, moved, box, self.params
            )
            if problem is not None:
                return self.fail(FailureReason.UNREACHABLE, problem)
            checked = "free surface"
        self.write(
            "target",
            Target(
                position_world=position,
                table_height_m=picked.table_height_m,
                size_m=picked.size_m,
                near_edge_world=edge,
            ),
        )
        self.feedback_message = (
            f"place at {[round(float(v), 3) for v in position]} ({checked})"
        )
        return Status.SUCCESS
