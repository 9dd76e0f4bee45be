"""``place``: set the held object down at the place target and check it stands.

The place primitive (from the library, chosen by context; the library gives the
grasp approach: one primitive, two skills) brings the object above the place
point; a straight move lowers it until it is where it was when picked up (its
bottom on the surface, if the grip has not moved), or ``release_height_m`` above
that; the gripper checks it still holds the object (else ``slip``), then opens;
the base backs away straight along the approach axis, the arm as it is,
and after a drop comes back down to where it carried the object; the head looks
at the place point and perception checks, from the camera alone, that an object
stands there as high as it was when picked up. Nothing there, or an object of
another height (a box on its side swaps its height with a footprint side), is
``knocked_over``.

The check looks only at the points within ``view_radius_m`` of the place point
and at the surface itself (a thin layer at the height detection measured): the
withdrawn hand is nearer to the camera than the object and its flat top would
otherwise be taken for the supporting surface (measured: the hand's top, 6 cm
above the dining table, won perception's highest-plane search in a whole frame;
in a disc alone, a tilted plane through the mug's rim did).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from numpy.typing import NDArray

from common import SPEC_CONFIG
from primitives.errors import UnknownNameError
from skills.approach import sideways_orientation
from skills.context import RobotHandles
from skills.errors import SkillInputError
from skills.failure import FailureReason
from skills.grip import grip_problem
from skills.hand_motion import primitive_approach, straight_move
from skills.keys import PLACE_TARGET
from skills.primitive_choice import choose_motion, no_primitive_plan
from skills.sequenced import SequencedSkill
from skills.steps import CheckStep, GoalStep, Step, WaitStep
from skills.surface import target_surface
from skills.target import Target
from world import RGBDFrame
from world.perception import (
    NotDetected,
    Segmentation,
    look_at,
    point_cloud,
)
from world.robot.names import HEAD_JOINTS
from world.wholebody.goals import BasePoseGoal, FollowMotionGoal

__all__ = ("Place", "PlaceParams", "crop_to_place", "standing_problem")

#: The head counts as still below this joint speed [rad/s].
_HEAD_STILL_RADPS = 0.02
#: Share of the checked points the supporting plane must hold. The crop keeps the
#: surface layer in the whole view, so the surface holds most of what is left
#: (measured at the check: 90-95 %, 10 trials on both tables); the placed object
#: holds the other 5-10 %, so its flat top alone could pass perception's 5 % for a
#: whole frame and, being higher, be taken for the surface.
_MIN_SURFACE_FRACTION = 0.3
#: Half-thickness of the surface layer the check keeps in view [m]: the plane's
#: measured height is within a few millimetres of the one seen at detection, and
#: the withdrawn hand's lowest parts stay more than 2 cm above the surface.
_SURFACE_BAND_M = 0.012


@dataclass(frozen=True, slots=True, kw_only=True)
class PlaceParams:
    """Parameters of ``place``.

    Attributes:
        primitive: a primitive name of the library, or ``auto``.
        above_m: the primitive ends this far above the place point [m].
        approach_speed_mps: average hand speed along the primitive [m/s].
        min_approach_s: shortest primitive duration [s].
        lower_s: duration of the straight move down [s].
        touch_N: the move down stops early where the wrist force has changed by
            this much (the object stands on the surface; the weight it no longer
            pulls with, then the push); below the safety stop's wrist limit, so
            setting an object down is not a collision [N].
        release_height_m: the object is let go this far above where it was when
            picked up [m]; 0 sets it down on the surface, more drops it.
        min_width_m: an opening below this before release means the object was
            lost on the way [m].
        min_contact_N: each finger must press with at least this force before
            release [N].
        release_s: time for the gripper to open [s].
        open_width_m: opening to release [m].
        withdraw_m: the base, and the hand with it, backs away this far along
            the approach axis [m]; more than ``view_radius_m`` plus the fingers'
            reach past the grasp point, so the hand is out of the checked disc.
        view_radius_m: the check looks at points this close (horizontally) to
            the place point [m].
        max_offset_m: the object must stand this close (horizontally) to the
            place point [m].
        size_tolerance: the perceived height may differ from the one seen at
            the pick-up by this share [-] ...
        size_tolerance_m: ... or by this much, whichever is larger [m].
        tolerance_m: position tolerance of the motions [m].
    """

    __pydantic_config__ = SPEC_CONFIG
    primitive: str = "auto"
    above_m: float = 0.03
    approach_speed_mps: float = 0.06
    min_approach_s: float = 2.5
    lower_s: float = 1.5
    touch_N: float = 4.0
    release_height_m: float = 0.0
    min_width_m: float = 0.008
    min_contact_N: float = 0.3
    release_s: float = 1.0
    open_width_m: float = 0.135
    withdraw_m: float = 0.20
    view_radius_m: float = 0.15
    max_offset_m: float = 0.10
    size_tolerance: float = 0.25
    size_tolerance_m: float = 0.02
    tolerance_m: float = 0.01

    def __post_init__(self) -> None:
        """Validate ranges."""
        if min(self.above_m, self.release_height_m) < 0.0:
            raise ValueError("above_m and release_height_m must be >= 0")
        if not 0.0 < self.size_tolerance < 1.0 or self.size_tolerance_m < 0.0:
            raise ValueError("need 0 < size_tolerance < 1 and size_tolerance_m >= 0")
        if not 0.0 < self.max_offset_m <= self.view_radius_m:
            raise ValueError("need 0 < max_offset_m <= view_radius_m")
        if self.withdraw_m <= 0.0:
            raise ValueError("withdraw_m must be positive")
        if self.touch_N <= 0.0:
            raise ValueError("touch_N must be positive")


def crop_to_place(
    frame: RGBDFrame,
    place_point_world: NDArray[np.float64],
    *,
    radius_m: float,
    surface_height_m: float,
    surface_band_m: float,
) -> RGBDFrame:
    """The frame with depth kept only around the place point and on the surface.

    A pixel keeps its depth when its world point is within ``radius_m``
    (horizontally) of the place point, or within ``surface_band_m`` of the
    surface's height anywhere: the supporting plane stays the largest plane in
    view (as in a whole frame), while the robot's own hand and anything else off
    the surface and away from the place drop out.

    Args:
        frame: one head RGB-D frame.
        place_point_world: the place point, (3,) [m].
        radius_m: horizontal radius of the kept disc [m].
        surface_height_m: height of the surface, as perceived before [m].
        surface_band_m: half-thickness of the kept surface layer [m].

    Returns:
        A new frame; colour, intrinsics and pose unchanged.
    """
    cloud = point_cloud(frame, stride=1)
    points = cloud.points_world
    offset = points[..., :2] - np.asarray(place_point_world)[:2]
    with np.errstate(invalid="ignore"):
        near = np.einsum("...i,...i->...", offset, offset) <= radius_m**2
        on_surface = np.abs(points[..., 2] - surface_height_m) <= surface_band_m
    keep = cloud.valid & (near | on_surface)
    depth = np.where(keep, frame.depth_m, np.float32(0.0)).astype(np.float32)
    return dataclasses.replace(frame, depth_m=depth)


def standing_problem(
    seen: Segmentation | NotDetected,
    place_point_world: NDArray[np.float64],
    picked_size_m: NDArray[np.float64],
    *,
    max_offset_m: float,
    size_tolerance: float,
    size_tolerance_m: float,
) -> str | None:
    """Whether perception shows the object standing at the place point.

    The object nearest the place point must be there and as high as it was when
    it was picked up: an object on its side or upside down swaps its height with
    a footprint side (a box) or loses it (a bowl in a bowl, a crushed cup). The
    footprint is not judged: the view at the pick-up may have seen the object
    half hidden behind its neighbours (a salt box in the kitchen's clutter,
    49 x 9 mm of its 90 x 55 mm), and a mug's changes with the view (its handle
    seen or not: 82 -> 107 mm); lying, an object whose footprint side is as high
    as it stands shows the same height and cannot be told from standing by its
    extents either.

    Args:
        seen: the segmentation of the view around the place point.
        place_point_world: where the object was put, (3,) [m].
        picked_size_m: its perceived extents when it was picked up (long side,
            short side, height), (3,) [m].
        max_offset_m: the nearest object must be this close horizontally [m].
        size_tolerance: the height may differ by this share of the picked one
            [-] ...
        size_tolerance_m: ... or by this much, whichever is larger [m].

    Returns:
        ``None`` when it stands, else what was seen, one sentence.
    """
    if isinstance(seen, NotDetected):
        return f"the place is not in view ({seen.message})"
    if not seen.candidates:
        return "nothing stands at the place point"
    place_xy = np.asarray(place_point_world)[:2]
    offsets = [
        float(np.linalg.norm(c.box.center_world[:2] - place_xy))
        for c in seen.candidates
    ]
    nearest = int(np.argmin(offsets))
    if offsets[nearest] > max_offset_m:
        return f"the nearest object is {offsets[nearest]:.3f} m from the place point"
    size = np.asarray(seen.candidates[nearest].box.size_m, dtype=np.float64)
    picked = np.asarray(picked_size_m, dtype=np.float64)
    allowed = max(size_tolerance * float(picked[2]), size_tolerance_m)
    if abs(float(size[2]) - float(picked[2])) > allowed:
        return (
            f"it looks {_mm(size)} (long x short x high), it was {_mm(picked)} "
            "when picked up"
        )
    return None


def _mm(size_m: NDArray[np.float64]) -> str:
    return " x ".join(f"{1000 * float(v):.0f}" for v in size_m) + " mm"


class Place(SequencedSkill[PlaceParams]):
    """Put the held object down at the place target and check it stands."""

    Params = PlaceParams
    INPUTS = MappingProxyType({"target": PLACE_TARGET})
    REPR_PARAMS = ("primitive", "above_m", "release_height_m")

    def on_robot_setup(self, robot: RobotHandles) -> None:
        """Check a named primitive exists and has x, y, z; build the checker."""
        if self.params.primitive != "auto":
            try:
                robot.library.primitive(self.params.primitive).subset(("x", "y", "z"))
            except UnknownNameError as exc:
                raise SkillInputError(self.name, exc) from exc
        shared = robot.perception
        params = shared.params
        self._perception = shared.with_params(
            dataclasses.replace(
                params,
                correction="extent",
                plane=dataclasses.replace(
                    params.plane,
                    min_fraction=max(params.plane.min_fraction, _MIN_SURFACE_FRACTION),
                ),
            )
        )

    def plan(self) -> Sequence[Step]:
        """Approach, lower, check the grip, release, withdraw, look, verify."""
        p = self.params
        robot = self.robot
        hsr = robot.hsr
        target = self.read("target", Target)
        motion = choose_motion(
            self.robot.library,
            "place",
            self.params.primitive,
            target,
            target_surface("auto", target, self.robot.hsr.spec),
        )
        if isinstance(motion, str):
            return no_primitive_plan(motion)
        place_point = np.array(target.position_world)
        release_point = place_point + np.array([0.0, 0.0, p.release_height_m])
        above = release_point + np.array([0.0, 0.0, p.above_m])
        orientation = sideways_orientation(hsr.base_pose().yaw_rad)
        back_dir = -orientation[:, 2]

        def approach() -> FollowMotionGoal:
            return primitive_approach(
                motion,
                robot.server,
                above,
                speed_mps=p.approach_speed_mps,
                min_duration_s=p.min_approach_s,
                orientation_world=orientation,
                tolerance_m=p.tolerance_m,
            )

        def lower() -> FollowMotionGoal:
            return straight_move(
                release_point,
                duration_s=p.lower_s,
                orientation_world=orientation,
                tolerance_m=p.tolerance_m,
                use_base=False,
                stop_at_contact_N=p.touch_N,
            )

        def still_held() -> str | None:
            problem = grip_problem(
                hsr, min_width_m=p.min_width_m, min_contact_N=p.min_contact_N
            )
            return None if problem is None else f"before release: {problem}"

        def withdraw() -> BasePoseGoal:
            # The base backs away, the arm as it is: withdrawn with the arm, the
            # hand comes back towards the body, and from the low table's place
            # the shoulder stalled at its upright limit 7 cm short (the base
            # joins the arm only when it is stretched).
            pose = hsr.base_pose()
            x, y = np.array([pose.x_m, pose.y_m]) + p.withdraw_m * back_dir[:2]
            return BasePoseGoal(x_m=float(x), y_m=float(y), yaw_rad=pose.yaw_rad)

        def down_again() -> FollowMotionGoal:
            # After a drop, back to the height the object was carried at: a hand
            # left higher hides the place from the head camera (measured: 15 cm
            # up and 20 cm back, it hid the noodle box entirely).
            here = robot.server.grasp_point_world()
            return straight_move(
                here - np.array([0.0, 0.0, p.release_height_m]),
                duration_s=p.lower_s,
                orientation_world=orientation,
                tolerance_m=p.tolerance_m,
                use_base=False,
            )

        def look() -> None:
            look_at(hsr, robot.kinematics, place_point)

        def head_still() -> bool:
            speeds = hsr.joint_velocities(HEAD_JOINTS)
            return bool(max(abs(float(v)) for v in speeds) < _HEAD_STILL_RADPS)

        def standing() -> str | None:
            frame = crop_to_place(
                hsr.rgbd(),
                place_point,
                radius_m=p.view_radius_m,
                surface_height_m=target.table_height_m,
                surface_band_m=_SURFACE_BAND_M,
            )
            seen = self._perception.segment(frame, rng=self.context.rng)
            return standing_problem(
                seen,
                place_point,
                target.size_m,
                max_offset_m=p.max_offset_m,
                size_tolerance=p.size_tolerance,
                size_tolerance_m=p.size_tolerance_m,
            )

        steps: list[Step] = [
            GoalStep("approach", approach),
            GoalStep("lower", lower),
            CheckStep("still held", still_held, FailureReason.SLIP),
            WaitStep(
                "release",
                lambda: hsr.command_gripper_width(p.open_width_m),
                min_s=p.release_s,
                max_s=p.release_s,
            ),
            GoalStep("withdraw", withdraw),
        ]
        if p.release_height_m > 0.0:
            steps.append(GoalStep("hand down", down_again))
        steps += [
            WaitStep("look", look, until=head_still, min_s=0.3, max_s=1.5),
            CheckStep("verify standing", standing, FailureReason.KNOCKED_OVER),
        ]
        return steps
