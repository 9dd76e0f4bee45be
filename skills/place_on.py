"""``place_on``: where to put the held object down on the surface in front of the robot.

``place_target`` puts the object back on the table it came from, beside where it
was. After ``move_to`` has brought the robot to another surface, this skill looks
at that surface (the head at each tilt in turn, as ``detect`` does), finds its
supporting plane and near edge in one RGB-D frame, and takes the first free spot
of a row along the near edge: ``depth_m`` beyond the edge, at the lateral offsets
``lateral_m`` (straight ahead first, then alternately right and left, further
out). A spot is free when every point seen on the held object's footprint there
(grown by ``margin_m``, a square of the footprint's longer side: the object may
have turned in the hand; the longer of the side seen at the pick-up and the one
the appearance model knows for the object it was identified as, and longer
ahead by what the pick-up's view missed) is on the plane: not beyond the
surface's edge and not on another object (``place_target.footprint_problem``).
The place point is at the height the object was held above its old surface, now
above this one.

Once the place is written the head goes up to ``rest_tilt_rad`` (-0.2 rad) and
the skill succeeds when it is there: tilted -0.45 rad or further down, the head's
face is in the way of the forearm as the arm swings from ``go`` up to its preplace
configuration (measured: 122 contact steps at -0.45 rad, none at -0.3 rad; the
jolt shook a held roll of duct tape out of the fingers).

Fails with ``not_detected`` when no tilt shows a surface with its near edge, and
with ``unreachable`` when no spot of the row is free.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from py_trees.common import Status

from common import SPEC_CONFIG
from skills.context import RobotHandles, SkillContext
from skills.failure import FailureReason
from skills.head import head_at, head_settled
from skills.keys import PLACE_TARGET, TARGET_POSE
from skills.place_target import PlaceTargetParams, footprint_problem
from skills.skill import Skill
from skills.target import Target
from world.errors import UnknownNameError
from world.perception import NotDetected, OrientedBox
from world.perception.edge import near_edge_distance_m

__all__ = ("PlaceOn", "PlaceOnParams")


@dataclass(frozen=True, slots=True, kw_only=True)
class PlaceOnParams:
    """Parameters of ``place_on``.

    Attributes:
        depth_m: the place's centre beyond the surface's near edge [m].
        lateral_m: lateral offsets of the spots tried, from the arm's line
            (``lateral_offset_m`` left of the base centre), in order [m].
        lateral_offset_m: the shoulder's offset left of the base centre [m].
        tilts_rad: head tilts to try in turn [rad].
        rest_tilt_rad: the head's tilt once the place is found [rad]: clear of
            the forearm's swing to the preplace configuration.
        pan_rad: head pan while looking [rad].
        settle_min_s, settle_max_s: the wait after moving the head [s].
        margin_m: the footprint checked is grown by this on every side [m].
        surface_tolerance_m: a point this near the plane is on the surface [m].
        min_free_fraction: share of the footprint's points that must be free.
        min_points: fewest points seen on the footprint to judge it.
    """

    __pydantic_config__ = SPEC_CONFIG
    depth_m: float = 0.14
    lateral_m: tuple[float, ...] = (0.0, -0.15, 0.15, -0.30, 0.30, -0.45, 0.45)
    lateral_offset_m: float = 0.078
    tilts_rad: tuple[float, ...] = (-0.45, -0.65, -0.85)
    rest_tilt_rad: float = -0.2
    pan_rad: float = 0.0
    settle_min_s: float = 0.3
    settle_max_s: float = 1.5
    margin_m: float = 0.02
    surface_tolerance_m: float = 0.01
    min_free_fraction: float = 0.97
    min_points: int = 30

    def __post_init__(self) -> None:
        """Validate ranges."""
        if self.depth_m <= 0.0 or not self.lateral_m or not self.tilts_rad:
            raise ValueError("need depth_m > 0, one lateral offset and one tilt")
        if not 0.0 <= self.settle_min_s <= self.settle_max_s:
            raise ValueError("need 0 <= settle_min_s <= settle_max_s")
        # The free-surface check's own validation.
        self.check_params()

    def check_params(self) -> PlaceTargetParams:
        """The free-surface check's settings."""
        return PlaceTargetParams(
            margin_m=self.margin_m,
            surface_tolerance_m=self.surface_tolerance_m,
            min_free_fraction=self.min_free_fraction,
            min_points=self.min_points,
        )


class PlaceOn(Skill[PlaceOnParams]):
    """Look at the surface ahead and write a free place on it."""

    Params = PlaceOnParams
    INPUTS = MappingProxyType({"picked": TARGET_POSE})
    OUTPUTS = MappingProxyType({"target": PLACE_TARGET})
    REPR_PARAMS = ("depth_m",)

    def on_setup(self, context: SkillContext) -> None:
        """Take the robot."""
        self._robot: RobotHandles = context.require_robot(self.name)
        self._tilt = 0
        self._since_s = 0.0
        self._last = ""

    def initialise(self) -> None:
        """Point the head at the first tilt."""
        self._tilt = 0
        self._last = ""
        self._done = ""
        self._look()

    def _look(self) -> None:
        self._robot.hsr.command_head(
            self.params.pan_rad, self.params.tilts_rad[self._tilt]
        )
        self._since_s = self.context.clock.now()

    def _settled(self) -> bool:
        return head_settled(
            self._robot.hsr,
            self.context.clock.now() - self._since_s,
            self.params.settle_min_s,
            self.params.settle_max_s,
        )

    def update(self) -> Status:
        """Wait for the head, look, and write the first free spot."""
        if self._done:
            return self._head_rested()
        if not self._settled():
            self.feedback_message = (
                f"looking at the surface (tilt {self.params.tilts_rad[self._tilt]})"
            )
            return Status.RUNNING
        status = self._try_frame()
        if status is Status.SUCCESS:
            self._robot.hsr.command_head(self.params.pan_rad, self.params.rest_tilt_rad)
            self._since_s = self.context.clock.now()
            self._done = self.feedback_message
            return self._head_rested()
        if status is not None:
            return status
        self._tilt += 1
        if self._tilt >= len(self.params.tilts_rad):
            return self.fail(
                FailureReason.NOT_DETECTED,
                f"no surface with its near edge at any of "
                f"{len(self.params.tilts_rad)} head tilts (last: {self._last})",
            )
        self._look()
        return Status.RUNNING

    def _try_frame(self) -> Status | None:
        """Judge one frame: a status, or ``None`` to look at the next tilt."""
        hsr = self._robot.hsr
        frame = hsr.rgbd()
        seg = self._robot.perception.segment(frame, rng=self.context.rng)
        if isinstance(seg, NotDetected):
            self._last = seg.message
            return None
        pose = hsr.base_pose()
        T = pose.T_world_base
        edge = near_edge_distance_m(frame, seg.plane, T)
        if edge is None:
            self._last = "the surface's near edge is not in view"
            return None
        picked = self.read("picked", Target)
        seen_side = float(max(picked.size_m[0], picked.size_m[1]))
        side = max(seen_side, self._known_side(picked))
        # Seen in part at the pick-up, the rest of it lies beyond what was seen,
        # away from the camera: ahead of the hand, as it is held.
        hidden = side - seen_side
        height = picked.size_m[2]
        plane_z = seg.plane.height_at(T[:2, 3] + T[:2, 0] * edge)
        held_above = float(picked.position_world[2] - picked.table_height_m)
        forward = edge + self.params.depth_m
        far = np.array([1e3, 1e3, 0.0])
        nothing = OrientedBox(center_world=far, size_m=np.zeros(3), yaw_rad=0.0)
        problems = []
        for lateral in self.params.lateral_m:
            left = self.params.lateral_offset_m + lateral
            centre = (T @ [forward, left, 0.0, 1.0])[:3]
            checked = (T @ [forward + 0.5 * hidden, left, 0.0, 1.0])[:3]
            checked[2] = plane_z + 0.5 * height
            footprint = OrientedBox(
                center_world=checked,
                size_m=np.array([side + hidden, side, height]),
                yaw_rad=pose.yaw_rad,
            )
            problem = footprint_problem(
                frame, seg.plane, footprint, nothing, self.params.check_params()
            )
            if problem is not None:
                problems.append(f"{lateral:+.2f} m: {problem}")
                continue
            position = np.array([centre[0], centre[1], plane_z + held_above])
            edge_world = (T @ [edge, left, plane_z, 1.0])[:3]
            self.write(
                "target",
                Target(
                    position_world=position,
                    table_height_m=plane_z,
                    size_m=np.array(picked.size_m),
                    near_edge_world=edge_world,
                ),
            )
            self.feedback_message = (
                f"place at {[round(float(v), 3) for v in position]} on the surface "
                f"at {plane_z:.3f} m ({lateral:+.2f} m aside; edge {edge:.3f} m ahead)"
            )
            return Status.SUCCESS
        return self.fail(
            FailureReason.UNREACHABLE,
            f"no free place on the surface at {plane_z:.3f} m: " + "; ".join(problems),
        )

    def _known_side(self, picked: Target) -> float:
        """How long the object it was identified as may be [m], or 0.

        The pick-up may have seen the object edge-on or half hidden (the
        kitchen's cookies box, 158 mm long, seen 58 x 21 mm): the appearance
        model's longer footprint side, its mean over the learned views plus its
        spread (cookies box 125 + 46 mm: the views saw it from several sides),
        is what the robot knows of an object it named with a match
        (``max_match_cost``).
        """
        perception = self._robot.perception
        model = perception.appearance
        seen = picked.detection
        if model is None or seen is None or seen.label is None:
            return 0.0
        if seen.score < math.exp(-perception.params.max_match_cost):
            return 0.0
        try:
            known = model.require(seen.label)
        except UnknownNameError:
            return 0.0
        return float(known.extents_mean_m[0] + known.extents_std_m[0])

    def _head_rested(self) -> Status:
        """SUCCESS once the head is back at its rest tilt (or has had long enough)."""
        if head_at(
            self._robot.hsr,
            self.params.pan_rad,
            self.params.rest_tilt_rad,
            self.context.clock.now() - self._since_s,
        ):
            self.feedback_message = self._done
            return Status.SUCCESS
        self.feedback_message = "place found; the head going back to its rest tilt"
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        """Nothing to cancel: the head stays where it looks."""
