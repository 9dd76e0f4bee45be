"""``detect``: find the object on the table with the head camera (eq. 8 centroid).

The head looks down at each tilt in turn; once it has settled, one RGB-D frame is
captured and perception looks for the object. The first detection becomes the
:class:`skills.target.Target` on the blackboard; if no tilt shows the object the
skill fails with ``not_detected``. With ``recentre``, a detection cut off by the
image's border (part of the object outside the view: its box is short on that
side) is not taken at once: the head turns to centre the object's visible points
and looks again, and the new view is taken (the cut one only if the object is not
found there); the skill succeeds once the head is back at the sweep's tilt, where
the arm's moves expect it. With ``find_edge``, a detection whose frame does not
show the table's near edge (the top runs off the image's bottom, as at the coffee
table) is followed by one more look, the head tilted down to ``edge_tilt_rad``, to
find it there: ``align`` and ``plan_grasp`` keep the base off the edge they know.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from types import MappingProxyType
from typing import Literal

from py_trees.common import Status

from common import SPEC_CONFIG
from skills.context import RobotHandles, SkillContext
from skills.errors import SkillSetupError
from skills.failure import FailureReason
from skills.head import head_at, head_settled
from skills.keys import TARGET_POSE
from skills.skill import Skill
from skills.target import Target
from world.perception import CentroidCorrection, Detection, look_at
from world.perception.edge import near_edge_distance_m
from world.robot.readings import RGBDFrame

__all__ = ("Detect", "DetectParams")


@dataclass(frozen=True, slots=True, kw_only=True)
class DetectParams:
    """Parameters of ``detect``.

    Attributes:
        object: the object id to look for (needs the appearance model), or
            ``None`` for any object on the surface (``choose``).
        choose: without ``object``, which object on the surface: the
            ``largest`` (the Table 1 campaigns have one) or the ``nearest`` to
            the base (a tidy-up takes the objects nearest first). A detect
            that asks for neither (``object`` unset, ``choose`` largest) after
            a target was written looks for that target the way it was chosen:
            the same object id, or the object nearest the old target (a
            recovery looking again for what it was picking).
        correction: grasp point from the visible points' mean (``"none"``, the
            paper's eq. 8) or from the fitted box centre (``"extent"``).
        pan_rad: head pan while looking [rad].
        tilts_rad: head tilts to try in turn, negative looks down [rad].
        settle_min_s: wait at least this long after moving the head [s].
        settle_max_s: capture after this long even if the head still moves [s].
        same_surface_m: when a detection was written before (a recovery looks
            again), an object seen on a surface more than this far above or
            below the earlier one is not taken: it left the table (fell to the
            floor or onto the robot) and an arm move planned for it would swing
            into the table [m]; ``None``: any surface.
        same_object_m: looking again for the object nearest the old target
            (the old target was chosen ``nearest``), the nearest object found
            must be within this of where it was (horizontally) [m]: one farther
            off is another object, and the one picked at has left the surface
            (a missed grasp of the tidy-up's mug, seed 310, carried it off on the
            fingers and dropped it on the floor; the noodle box, 0.20 m away,
            was taken for it and the table later seen clear).
        recentre: look again with the object centred when a detection touches
            the image's border (off by default: the paper's pipeline and the
            baseline campaigns detect once; the planning trees turn it on).
        find_edge: when the detection's frame does not show the table's near
            edge, look once more with the head at ``edge_tilt_rad`` to find it
            (off by default, as ``recentre``; the planning trees turn it on).
        edge_tilt_rad: the head's tilt for that look [rad].
    """

    __pydantic_config__ = SPEC_CONFIG
    object: str | None = None
    choose: Literal["largest", "nearest"] = "largest"
    correction: CentroidCorrection = "none"
    pan_rad: float = 0.0
    tilts_rad: tuple[float, ...] = (-0.45, -0.65, -0.85)
    settle_min_s: float = 0.3
    settle_max_s: float = 1.5
    same_surface_m: float | None = None
    same_object_m: float = 0.12
    recentre: bool = False
    find_edge: bool = False
    edge_tilt_rad: float = -1.0

    def __post_init__(self) -> None:
        """Validate ranges."""
        if not self.tilts_rad:
            raise ValueError("tilts_rad needs at least one tilt")
        if not 0.0 <= self.settle_min_s <= self.settle_max_s:
            raise ValueError("need 0 <= settle_min_s <= settle_max_s")
        if not 0.0 < self.same_object_m <= 1.0:
            raise ValueError("same_object_m must be in (0, 1]")


class Detect(Skill[DetectParams]):
    """Look at the table and detect the object; write its :class:`Target`."""

    Params = DetectParams
    OUTPUTS = MappingProxyType({"target": TARGET_POSE})
    REPR_PARAMS = ("object", "correction")

    def on_setup(self, context: SkillContext) -> None:
        """Take the robot and build the perception this node uses."""
        self._robot: RobotHandles = context.require_robot(self.name)
        shared = self._robot.perception
        if self.params.object is not None and shared.appearance is None:
            raise SkillSetupError(
                self.name,
                f"looking for {self.params.object!r} needs an appearance model in "
                "the context's perception",
            )
        self._perception = shared.with_params(
            dataclasses.replace(shared.params, correction=self.params.correction)
        )
        self._tilt = 0
        self._since_s = 0.0
        self._last_message = ""
        self._cut: tuple[Detection, RGBDFrame] | None = None
        self._seen: tuple[Detection, RGBDFrame] | None = None
        self._edge_for: tuple[Detection, RGBDFrame] | None = None
        self._edge_m: float | None = None

    def initialise(self) -> None:
        """Point the head at the first tilt."""
        self._tilt = 0
        self._last_message = ""
        self._cut = None
        self._seen = None
        self._edge_for = None
        self._edge_m = None
        self._look()

    def _look(self) -> None:
        self._robot.hsr.command_head(
            self.params.pan_rad, self.params.tilts_rad[self._tilt]
        )
        self._since_s = self.context.clock.now()

    def _head_back(self) -> bool:
        """Whether the head is at the sweep's angles (or has had long enough)."""
        return head_at(
            self._robot.hsr,
            self.params.pan_rad,
            self.params.tilts_rad[self._tilt],
            self.context.clock.now() - self._since_s,
        )

    def _settled(self) -> bool:
        return head_settled(
            self._robot.hsr,
            self.context.clock.now() - self._since_s,
            self.params.settle_min_s,
            self.params.settle_max_s,
        )

    def update(self) -> Status:
        """Wait for the head, then capture and detect; try the next tilt if needed."""
        if self._seen is not None:
            # Back to where the sweep looked, then the target.
            if self._head_back():
                return self._found(*self._seen)
            return Status.RUNNING
        if self._edge_for is not None:
            if not self._settled():
                self.feedback_message = "looking down for the table's near edge"
                return Status.RUNNING
            seen, frame = self._edge_for
            self._edge_m = near_edge_distance_m(
                self._robot.hsr.rgbd(),
                seen.plane,
                self._robot.hsr.base_pose().T_world_base,
            )
            self._seen = (seen, frame)
            self._look()
            return Status.RUNNING
        if not self._settled():
            self.feedback_message = (
                "looking again, the object centred"
                if self._cut is not None
                else f"looking (tilt {self.params.tilts_rad[self._tilt]})"
            )
            return Status.RUNNING
        hsr = self._robot.hsr
        frame = hsr.rgbd()
        wanted, nearest_to = self._wanted()
        result = self._perception.detect(
            frame, rng=self.context.rng, target=wanted, nearest_to_xy=nearest_to
        )
        refused = (
            self._elsewhere(result, wanted, nearest_to)
            if isinstance(result, Detection)
            else None
        )
        if isinstance(result, Detection) and refused is None:
            if result.cut_off and self.params.recentre and self._cut is None:
                self._cut = (result, frame)
                self._centre_on(result)
                return Status.RUNNING
            return self._found_or_return(result, frame)
        if self._cut is not None:
            # Looking at it again lost it: the cut-off view is all there is.
            return self._found_or_return(*self._cut)
        if isinstance(result, Detection):
            self._last_message = refused or ""
        else:
            self._last_message = result.message
        self._tilt += 1
        if self._tilt >= len(self.params.tilts_rad):
            target = self.params.object or "object"
            return self.fail(
                FailureReason.NOT_DETECTED,
                f"no {target} at any of {len(self.params.tilts_rad)} head tilts "
                f"(last: {self._last_message})",
            )
        self._look()
        return Status.RUNNING

    def _wanted(self) -> tuple[str | None, tuple[float, float] | None]:
        """The object id to ask for and the point to take the nearest object to."""
        p = self.params
        if p.object is not None:
            return p.object, None
        if p.choose == "nearest":
            base = self._robot.hsr.base_pose()
            return None, (base.x_m, base.y_m)
        if self.has("target"):
            before = self.read("target", Target)
            if before.chosen == "nearest":
                xy = before.position_world
                return None, (float(xy[0]), float(xy[1]))
            if before.chosen != "largest" and self._perception.appearance is not None:
                return before.chosen, None
        return None, None

    def _chosen(self) -> str:
        """How this detection chose its object (``Target.chosen``)."""
        wanted, nearest_to = self._wanted()
        if wanted is not None:
            return wanted
        return "largest" if nearest_to is None else "nearest"

    def _found_or_return(self, result: Detection, frame: RGBDFrame) -> Status:
        """The target now, or after the head is back from a centred look.

        Turned down and aside the head is in the way of the arm's moves, which
        are planned for the sweep's tilt: it goes back there, and the skill
        succeeds once it has settled, with ``result`` (the centred look's
        detection, or the cut-off one when the centred look lost the object).
        """
        pose = self._robot.hsr.base_pose()
        if (
            self.params.find_edge
            and near_edge_distance_m(frame, result.plane, pose.T_world_base) is None
        ):
            self._edge_for = (result, frame)
            self._robot.hsr.command_head(self.params.pan_rad, self.params.edge_tilt_rad)
            self._since_s = self.context.clock.now()
            self.feedback_message = "found; looking down for the table's near edge"
            return Status.RUNNING
        if self._cut is None:
            return self._found(result, frame)
        self._seen = (result, frame)
        self._look()
        self.feedback_message = "found; the head going back to the sweep's tilt"
        return Status.RUNNING

    def _found(self, result: Detection, frame: RGBDFrame) -> Status:
        """Write the target of ``result`` seen in ``frame``."""
        pose = self._robot.hsr.base_pose()
        edge = (
            self._edge_m
            if self._edge_for is not None
            else near_edge_distance_m(frame, result.plane, pose.T_world_base)
        )
        edge_world = None
        if edge is not None:
            edge_world = (pose.T_world_base @ [edge, 0.0, result.table_height_m, 1.0])[
                :3
            ]
        self.write(
            "target",
            Target(
                position_world=result.position_world,
                table_height_m=result.table_height_m,
                size_m=result.box.size_m,
                near_edge_world=edge_world,
                detection=result,
                frame=frame,
                chosen=self._chosen(),
            ),
        )
        cut = f" (cut off at the {', '.join(result.cut_off)})" if result.cut_off else ""
        self.feedback_message = (
            f"found {result.label or 'an object'} at "
            f"{[round(float(v), 3) for v in result.position_world]}{cut}"
        )
        return Status.SUCCESS

    def _centre_on(self, seen: Detection) -> None:
        """Turn the head so the centre of what was seen is on the optical axis."""
        look_at(self._robot.hsr, self._robot.kinematics, seen.box.center_world)
        self._since_s = self.context.clock.now()
        self.feedback_message = (
            f"cut off at the {', '.join(seen.cut_off)}: looking again, centred"
        )

    def _elsewhere(
        self,
        found: Detection,
        wanted: str | None,
        nearest_to: tuple[float, float] | None,
    ) -> str | None:
        """Why ``found`` is not taken, or ``None``.

        On another surface than before (``same_surface_m``), or, looked for as
        the object nearest the old target, too far from it (``same_object_m``).
        ``wanted`` and ``nearest_to`` are what the look asked for (``_wanted``).
        """
        if not self.has("target"):
            return None
        before = self.read("target", Target)
        limit = self.params.same_surface_m
        if (
            limit is not None
            and abs(found.table_height_m - before.table_height_m) > limit
        ):
            return (
                f"an object on a surface at {found.table_height_m:.2f} m, not on the "
                f"table at {before.table_height_m:.2f} m where it was"
            )
        if (
            wanted is None
            and nearest_to is not None
            and self.params.choose != "nearest"
        ):
            off = math.hypot(
                float(found.position_world[0]) - nearest_to[0],
                float(found.position_world[1]) - nearest_to[1],
            )
            if off > self.params.same_object_m:
                return (
                    f"the nearest object is {off:.2f} m from where the one picked at "
                    f"was (another one: more than {self.params.same_object_m:.2f} m)"
                )
        return None

    def terminate(self, new_status: Status) -> None:
        """Nothing to cancel: the head simply stays where it looks."""
