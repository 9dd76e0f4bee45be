"""``plan_grasp``: choose a grasp approach, and predict its failures before moving.

For the detected target, each approach of ``configs/approaches/`` that applies to
what perception saw (:func:`skills.approach.applicable`) is planned and checked
without moving anything:

1. its grasp orientation, grasp point and approach point (the grasp point moved
   back along the approach axis by the approach's offset);
2. the base placed so the arm reaches the approach point, and a pregrasp
   computed there: the arm configuration, found by the whole-body server's reach
   check, that puts the hand the approach's ``pregrasp_back_m`` behind and
   ``pregrasp_up_m`` above the approach point in its orientation (the approach's
   hand-written ``pregrasp`` only when none is found);
3. the goals ``grasp`` will send, its primitive from there to the approach point
   and the straight move to the grasp point, run by the server's own follow
   executor on the kinematic model (:mod:`world.wholebody.preview`): a goal it
   does not reach, or a path holding the lift or the shoulder at a limit, is
   ``unreachable``;
4. the sweep of every robot collision geom (:class:`world.robot.RobotCollision`)
   along that path against the perceived table top (a slab from the seen near
   edge) and the object's fitted box: a clearance below the margin is a
   ``predicted_collision``, naming the geom, the obstacle and where on the path;
5. the closing fingers against the table, and the swing to the pregrasp (the base
   drive, then the joint move through the surface's via; through the arm raised
   first, or down onto the pregrasp from above, when it meets an obstacle).

The approaches are ranked (feasible first, in the order given, then by clearance)
and the first feasible one is written to the blackboard as a :class:`GraspPlan`
for ``pregrasp`` and ``grasp``; when none is feasible the skill fails with the
first approach's reason before anything moves. Everything comes from the robot's
senses and its own model: the detection, the base pose, the joint states.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from common import SPEC_CONFIG
from common.errors import InputError
from primitives.stepper import DMPStepper
from skills.approach import (
    ApproachSpec,
    InsertRule,
    applicable,
    grasp_point,
    grasp_rotation,
    load_approaches,
    width_across_fingers,
)
from skills.context import RobotHandles
from skills.errors import SkillInputError, SkillSetupError
from skills.failure import Failure, FailureReason
from skills.hand_motion import straight_move
from skills.keys import FAILURE, GRASP_PLAN, TARGET_POSE
from skills.sequenced import SequencedSkill
from skills.skill import Skill
from skills.steps import Step, StepStatus
from skills.surface import target_surface
from skills.target import Target
from world.perception import Detection
from world.robot.collision import Clearance, Obstacle, RobotCollision, box_obstacle
from world.robot.names import ARM_JOINTS, BASE_JOINTS, GRASP_SITE, GRIPPER_JOINT
from world.rotations import rotation_error
from world.wholebody.goals import FollowMotionGoal, MotionOutcome

__all__ = (
    "ApproachPrediction",
    "GraspPlan",
    "PlanGrasp",
    "PlanGraspParams",
    "current_plan",
)

FloatArray = NDArray[np.float64]

#: Starting points for the pregrasp search per orientation (the reach check also
#: starts from the current configuration): the palm down needs the wrist bent down
#: from an arm near horizontal, which the search does not find from the arm raised.
_PREGRASP_SEEDS: dict[str, tuple[dict[str, float], ...]] = {
    "top_down": (
        {"arm_lift_joint": 0.55, "arm_flex_joint": -1.25, "wrist_flex_joint": -1.88},
        {"arm_lift_joint": 0.5, "arm_flex_joint": -1.3, "wrist_flex_joint": -1.8},
        {"arm_lift_joint": 0.3, "arm_flex_joint": -1.57, "wrist_flex_joint": -1.57},
    ),
    "angled": (
        {"arm_lift_joint": 0.4, "arm_flex_joint": -1.2, "wrist_flex_joint": -1.2},
    ),
}

#: Thickness of the perceived table top as an obstacle [m].
_SLAB_M = 0.03

#: The finger geoms: the closing check asks where they end up.
_FINGER_GEOMS = (
    "hand_l_proximal_phalanx",
    "hand_l_distal_phalanx",
    "hand_l_finger_pad",
    "hand_r_proximal_phalanx",
    "hand_r_distal_phalanx",
    "hand_r_finger_pad",
)
#: The obstacles made of the other objects seen on the surface are named so.
_NEIGHBOUR = "neighbour_"


#: The straight move in of an ``insert: vertical`` approach.
_DOWN = np.array([0.0, 0.0, -1.0])
_DOWN.setflags(write=False)

#: A raised grasp point stays at least this far below the object's top [m].
_TOP_KEEP_M = 0.02


@dataclass(frozen=True, slots=True, kw_only=True)
class PlanGraspParams:
    """Parameters of ``plan_grasp``.

    Attributes:
        approaches: the approaches to consider, in order of preference
            (``configs/approaches/<name>.yaml``).
        approach_speed_mps: mean hand speed along the primitive, as ``grasp``
            executes it [m/s].
        min_approach_s: shortest primitive duration [s].
        insert_speed_mps: peak hand speed of the straight move in, as ``grasp``
            executes it [m/s].
        use_base: the base joins near the arm's singularity, as in ``grasp``.
        check_every: the sweep checks the previewed path every this many
            control periods (and at its end) [-].
        table_margin_m: a robot geom closer than this to the perceived table top is
            a predicted collision [m].
        object_margin_m: ... closer than this to the object's box, on the
            primitive's part of the path (the straight move in ends at it) [m].
        table_depth_m: the perceived table top reaches this far from its seen near
            edge [m].
        unseen_edge_m: when the near edge was not seen, the table top is taken
            to begin this far ahead of the base where the plan puts it (its
            front: the HSR's base is 0.43 m across) [m]. Taken 15 cm before the
            object instead, the coffee table's edge was 16 cm nearer than
            planned, and a forearm planned clear by 1.2 cm touched the table at
            34 N (stress ball, seed 104 of ``table1_approaches``).
        orientation_tolerance_deg: the pregrasp must hold the approach's
            orientation this well [deg].
        tolerance_m: reach tolerance of the pregrasp and of the previewed goals [m].
        open_width_m: the finger opening on the approach, as ``grasp`` opens [m].
        preshape_margins_m: when the open fingers would meet a neighbouring
            object, the plan is made again with them opened only to the
            object's perceived width across them plus each of these on each
            side in turn (the pre-shape ``grasp`` then opens to) [m].
        limit_margin: a waypoint that needs the lift within this share of its
            range of a limit is unreachable: the servo would push on its stop [-].
        min_edge_distance_m: a base placed for the approach stays at least this
            far behind a high table's seen near edge [m]. The sweep and the swing
            check see the table top, not what is under it, nor the arm's swing up
            from below a high top's edge, which needs room in front of it.
        low_min_edge_distance_m: the same for a low table, whose top the arm
            passes above (0.25 m: the base's front 3.5 cm from the edge) [m].
        min_base_move_m: a base placement nearer than this to where the base is
            is not driven to [m].
        enforce: fail before moving when no approach is feasible; ``False`` runs
            the best-ranked planned approach anyway and only records the
            prediction (to measure the prediction against what happens).
        felt_obstacle_m: after a collision (the latest failure on the
            blackboard), a cube this wide around where the hand was when the
            wrist felt it is an obstacle too: what the camera did not see (a
            glass shelf) but the arm touched (0: off) [m].
        raise_grasp_m: raise the grasp point by this much, keeping it at least
            2 cm below the object's top: more room under the hand and the forearm
            (a recovery after a collision) [m].
        raise_steps_m: when the sweep predicts a robot geom other than the
            fingers meeting the table (the forearm under a far reach), plan the
            approach again with the grasp point raised by each of these in turn,
            keeping it at least 2 cm below the object's top; the first feasible
            one is kept [m].
        back_steps_m: when the path leaves the arm's reach (on the way in the
            hand comes too near the body for the arm: its flex joint at the
            upright limit), plan again with the base placed this much further
            back, each in turn [m].
        min_pinch_m: a grasp raised so the closing fingertips clear the table
            must still have them at least this far below the object's top (the
            pads pinch its side) [m].
        closing_squeeze_m: the closing check puts the fingers this much narrower
            than the object seen: a soft object gives under the grip, and the
            fingers swing further forward as they close further [m].
        closing_clearance_m: the closing fingertips end at least this far above
            the perceived table; the grasp is raised until they do. Lower than
            ``table_margin_m``: the pads of a flat object's grasp must reach down
            its side (the sponge, 14 mm high, slid between pads 5 mm up and
            held between pads 1 mm up) [m].
        high_via, low_via: the robot file's configuration the arm passes through
            on its way to a high or low surface's pregrasp, or ``None``; the
            default raises the lift first so the arm's swing down to a low
            table passes above the objects (as ``pregrasp`` without a plan).
        swing_step_rad: the swing to the pregrasp (the base driving with the
            arm as it is, then the arm's joints on one profile, through the
            via) is checked against the obstacles at every this much joint
            motion [rad or m]; 0: not checked.
        swing_margin_m: a robot geom closer than this to an obstacle on the
            swing is a predicted collision [m]. Below ``table_margin_m``: the
            swing is a joint move between two checked configurations, and the
            dining table's sponge, seed 105, swings by its fingertips 2.7 mm
            above the table top's edge and grasps.
        swing_via: the robot file's configuration whose arm (its lift aside)
            the swing passes through when the direct one meets an obstacle: the
            arm upright and the hand ahead of it (``neutral``), from which the
            lift rises without the fingers meeting the head, as they do in the
            ``go`` pose's (the collision check knows the obstacles, not the
            robot's own body).
        swing_above_m: when the swing meets an obstacle, it is planned again
            through the arm raised first (``swing_via``) at the pregrasp's lift
            height, then through the pregrasp this much higher (the hand comes
            down onto it) [m].
        prefer_untried: rank feasible approaches not yet chosen in this run
            (the previous plan on the blackboard lists them) before those
            already tried: a recovery grasps "with the next approach", and falls
            back to a tried one only when no other is feasible.
    """

    __pydantic_config__ = SPEC_CONFIG
    approaches: tuple[str, ...] = (
        "sideways",
        "sideways_wall_tilted",
        "sideways_wall",
        "sideways_tilted",
        "angled",
        "top_down",
    )
    approach_speed_mps: float = 0.06
    min_approach_s: float = 2.5
    insert_speed_mps: float = 0.06
    use_base: bool = True
    check_every: int = 3
    table_margin_m: float = 0.003
    object_margin_m: float = 0.0
    table_depth_m: float = 1.2
    unseen_edge_m: float = 0.25
    orientation_tolerance_deg: float = 10.0
    tolerance_m: float = 0.01
    open_width_m: float = 0.135
    preshape_margins_m: tuple[float, ...] = (0.025, 0.015)
    limit_margin: float = 0.005
    min_edge_distance_m: float = 0.33
    low_min_edge_distance_m: float = 0.25
    min_base_move_m: float = 0.02
    enforce: bool = True
    felt_obstacle_m: float = 0.0
    raise_grasp_m: float = 0.0
    raise_steps_m: tuple[float, ...] = (0.01, 0.02, 0.03)
    back_steps_m: tuple[float, ...] = (0.05, 0.10)
    min_pinch_m: float = 0.008
    closing_squeeze_m: float = 0.01
    closing_clearance_m: float = 0.001
    high_via: str | None = None
    low_via: str | None = "pregrasp_low_via"
    swing_step_rad: float = 0.05
    swing_above_m: float = 0.10
    swing_margin_m: float = 0.0
    swing_via: str = "neutral"
    prefer_untried: bool = False

    def __post_init__(self) -> None:
        """Validate ranges."""
        if not self.approaches:
            raise ValueError("approaches: name at least one")
        if not 0.0 <= self.raise_grasp_m <= 0.2:
            raise ValueError("raise_grasp_m must be in [0, 0.2]")
        if any(not 0.0 < r <= 0.2 for r in self.raise_steps_m) or list(
            self.raise_steps_m
        ) != sorted(set(self.raise_steps_m)):
            raise ValueError("raise_steps_m must rise, each in (0, 0.2]")
        if any(not 0.0 < b <= 0.5 for b in self.back_steps_m) or list(
            self.back_steps_m
        ) != sorted(set(self.back_steps_m)):
            raise ValueError("back_steps_m must rise, each in (0, 0.5]")
        if not (
            0.0 <= self.min_pinch_m <= 0.05
            and 0.0 <= self.closing_squeeze_m <= 0.05
            and 0.0 <= self.closing_clearance_m <= 0.05
        ):
            raise ValueError(
                "min_pinch_m, closing_squeeze_m and closing_clearance_m must be in "
                "[0, 0.05]"
            )
        if not (
            0.0 <= self.swing_step_rad <= 0.5
            and 0.0 <= self.swing_above_m <= 0.5
            and 0.0 <= self.swing_margin_m <= 0.05
        ):
            raise ValueError(
                "swing_step_rad and swing_above_m must be in [0, 0.5], "
                "swing_margin_m in [0, 0.05]"
            )
        if not 1 <= self.check_every <= 100:
            raise ValueError("check_every must be in [1, 100]")
        if any(not 0.005 <= m <= 0.05 for m in self.preshape_margins_m) or list(
            self.preshape_margins_m
        ) != sorted(set(self.preshape_margins_m), reverse=True):
            raise ValueError("preshape_margins_m must fall, each in [0.005, 0.05]")


@dataclass(frozen=True, slots=True, kw_only=True)
class ApproachPrediction:
    """What planning predicts for one approach.

    Attributes:
        approach: its name.
        feasible: no predicted failure.
        failure: the predicted failure (``unreachable``, ``predicted_collision``),
            or ``None``.
        message: why, or a summary of a feasible plan.
        min_clearance_m: the smallest clearance along the path (table or object)
            [m]; ``nan`` when not computed.
        closest: the geom and obstacle of that clearance (``wrist_roll_housing/
            table``).
    """

    approach: str
    feasible: bool
    failure: FailureReason | None
    message: str
    min_clearance_m: float = math.nan
    closest: str = ""


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class GraspPlan:
    """The chosen approach, ready for ``pregrasp`` and ``grasp`` (blackboard).

    Attributes:
        target: the target it was planned for.
        approach: the approach.
        orientation_world: the grasp orientation, (3, 3).
        grasp_point_world: where the grasp point closes, (3,) [m].
        approach_point_world: where the primitive ends, (3,) [m].
        pregrasp: arm joint positions of the computed pregrasp, or ``None`` to
            use the approach's named configuration.
        pregrasp_name: the approach's hand-written fallback, if used.
        base_world: where the base goes before the pregrasp, ``(x, y, yaw)`` in
            the odometry frame, or ``None`` to stay (the whole-body reach check
            placed it so the arm reaches the approach without the base).
        primitive: the library primitive of the approach for this surface.
        path_world: the planned grasp-point path (primitive, then the straight
            move), (n, 3) [m], for the recording.
        ranking: every approach's prediction, the chosen one first.
        tried: the approaches chosen by this and earlier plans of the run, in
            order (this plan's last).
        pregrasp_via: the arm configurations passed through on the way to the
            pregrasp, in order, each with its name (the surface's via, and those
            the swing check added).
        swing: what the swing check changed (``"the lift raised first"``), or
            ``""``.
        open_width_m: the finger opening ``grasp`` opens to before the approach
            (a pre-shape narrower than fully open between neighbours), or
            ``None`` for its own.
    """

    target: Target
    approach: ApproachSpec
    orientation_world: FloatArray
    grasp_point_world: FloatArray
    approach_point_world: FloatArray
    pregrasp: Mapping[str, float] | None
    pregrasp_name: str | None
    base_world: tuple[float, float, float] | None
    primitive: str
    path_world: FloatArray
    ranking: tuple[ApproachPrediction, ...] = field(default_factory=tuple)
    tried: tuple[str, ...] = ()
    pregrasp_via: tuple[tuple[str, Mapping[str, float]], ...] = ()
    swing: str = ""
    open_width_m: float | None = None

    def summary(self) -> dict[str, object]:
        """The plan as plain data, for the trial record."""
        chosen = next(
            (p for p in self.ranking if p.approach == self.approach.name), None
        )
        predicted = None
        if chosen is not None and chosen.failure is not None:
            predicted = chosen.failure.value
        return {
            "approach": self.approach.name,
            "primitive": self.primitive,
            "predicted_failure": predicted,
            "base_moved": self.base_world is not None,
            "grasp_point_world": [round(float(v), 4) for v in self.grasp_point_world],
            "approach_point_world": [
                round(float(v), 4) for v in self.approach_point_world
            ],
            # the approaches earlier plans of the run chose (only after a
            # recovery planned again, so earlier records compare as before)
            **({"tried": list(self.tried[:-1])} if len(self.tried) > 1 else {}),
            # only when the swing to the pregrasp was changed (so other records
            # compare as before)
            **({"swing": self.swing} if self.swing else {}),
            # only for a pre-shaped hand (so other records compare as before)
            **(
                {"open_width_m": round(self.open_width_m, 4)}
                if self.open_width_m is not None
                else {}
            ),
            "ranking": [
                {
                    "approach": p.approach,
                    "feasible": p.feasible,
                    "failure": None if p.failure is None else p.failure.value,
                    "message": p.message,
                    "min_clearance_m": (
                        None
                        if math.isnan(p.min_clearance_m)
                        else round(p.min_clearance_m, 4)
                    ),
                    "closest": p.closest,
                }
                for p in self.ranking
            ],
        }


def current_plan(skill: Skill[Any], target: Target) -> GraspPlan | None:
    """The grasp plan on ``skill``'s ``plan`` port, if it was made for ``target``.

    ``pregrasp`` and ``grasp`` follow a plan only for the target they act on; a
    plan for an earlier detection, or none, leaves them to their own defaults.
    """
    if not skill.has("plan"):
        return None
    plan = skill.read("plan", object)
    return plan if isinstance(plan, GraspPlan) and plan.target is target else None


class _PlanStep(Step):
    """One tick: plan every approach, write the best, or fail with its reason."""

    def __init__(self, skill: PlanGrasp) -> None:
        super().__init__("plan")
        self._skill = skill

    def start(self, robot: RobotHandles, now_s: float) -> None:
        """Nothing to start."""

    def poll(self, robot: RobotHandles, now_s: float) -> StepStatus:
        """Plan now (the robot stands still; nothing moves)."""
        plan, ranking = self._skill.plan_now()
        self._skill.last_ranking = ranking
        if plan is None:
            first = ranking[0] if ranking else None
            reason = FailureReason.UNREACHABLE
            if any(p.failure is FailureReason.PREDICTED_COLLISION for p in ranking):
                reason = FailureReason.PREDICTED_COLLISION
            detail = "; ".join(f"{p.approach}: {p.message}" for p in ranking)
            return StepStatus(
                failure=reason,
                message=f"plan: no approach is feasible ({detail})"
                if first is not None
                else "plan: no approach applies",
            )
        self._skill.write("plan", plan)
        chosen = next(p for p in ranking if p.approach == plan.approach.name)
        verdict = chosen.message if chosen.feasible else f"predicted: {chosen.message}"
        return StepStatus(done=True, message=f"plan: {plan.approach.name} ({verdict})")


class PlanGrasp(SequencedSkill[PlanGraspParams]):
    """Choose the grasp approach for the target; predict failures before moving."""

    Params = PlanGraspParams
    INPUTS = MappingProxyType({"target": TARGET_POSE, "failure": FAILURE})
    OPTIONAL_INPUTS = frozenset({"failure"})
    OUTPUTS = MappingProxyType({"plan": GRASP_PLAN})
    REPR_PARAMS = ("approaches",)

    def on_robot_setup(self, robot: RobotHandles) -> None:
        """Load the approaches and check their primitives exist."""
        try:
            self._approaches = load_approaches(self.params.approaches)
        except InputError as exc:
            raise SkillInputError(self.name, exc) from exc
        for spec in self._approaches:
            for name in spec.primitives.values():
                try:
                    robot.library.primitive(name)
                except InputError as exc:
                    raise SkillSetupError(
                        self.name, f"approach {spec.name}: {exc}"
                    ) from exc
        p = self.params
        robot.check_configurations(self.name, (p.high_via, p.low_via, p.swing_via))
        self._collision = RobotCollision(robot.kinematics)
        self.last_ranking: tuple[ApproachPrediction, ...] = ()

    def plan(self) -> Sequence[Step]:
        """One step: plan, and write the plan or fail."""
        return (_PlanStep(self),)

    # ------------------------------------------------------------- planning
    def plan_now(self) -> tuple[GraspPlan | None, tuple[ApproachPrediction, ...]]:
        """Plan every applicable approach for the target; the best and the ranking."""
        target = self.read("target", Target)
        hsr = self.robot.hsr
        detection = target.detection
        if detection is None:
            miss = ApproachPrediction(
                approach="-",
                feasible=False,
                failure=FailureReason.UNREACHABLE,
                message="the target has no detection to plan from",
            )
            return None, (miss,)
        pose = hsr.base_pose()
        surface = target_surface("auto", target, hsr.spec)
        kept, reasons = applicable(self._approaches, detection, surface, pose.yaw_rad)
        results: list[tuple[ApproachPrediction, GraspPlan | None]] = []
        for spec in kept:
            results.append(self._plan_searched(spec, target, surface))
        order = {spec.name: k for k, spec in enumerate(self._approaches)}
        tried = self.read("plan", GraspPlan).tried if self.has("plan") else ()
        avoid = set(tried) if self.params.prefer_untried else set()
        results.sort(
            key=lambda r: (
                not r[0].feasible,
                r[0].approach in avoid,
                order[r[0].approach],
                -(r[0].min_clearance_m if not math.isnan(r[0].min_clearance_m) else 0),
            )
        )
        ranking = [r[0] for r in results]
        for name, why in reasons.items():
            ranking.append(
                ApproachPrediction(
                    approach=name,
                    feasible=False,
                    failure=None,
                    message=f"does not apply: {why}",
                )
            )
        usable = [r for r in results if r[1] is not None]
        best = None
        if results and results[0][0].feasible:
            best = results[0][1]
        elif not self.params.enforce and usable:
            best = usable[0][1]
        ranked = tuple(ranking)
        if best is not None:
            best = dataclasses.replace(
                best, ranking=ranked, tried=(*tried, best.approach.name)
            )
        return best, ranked

    def _plan_searched(
        self, spec: ApproachSpec, target: Target, surface: str
    ) -> tuple[ApproachPrediction, GraspPlan | None]:
        """Plan ``spec``; again with a small change where that answers the failure.

        The arm meeting the table (not the fingers): the grasp raised by each of
        ``raise_steps_m`` in turn. The path leaving the arm's reach (the hand too
        near the body on the way in): the base placed back by each of
        ``back_steps_m``. The open fingers meeting a neighbouring object: the
        hand pre-shaped, opened only each of ``preshape_margins_m`` wider on
        each side than the object across the fingers. The first feasible plan
        is kept, its prediction saying what changed; the first plan when none
        is.
        """
        p = self.params
        base = p.raise_grasp_m
        first = self._plan_one(spec, target, surface, base, 0.0)
        prediction = first[0]
        if prediction.feasible:
            return first
        variants: list[tuple[str, float, float, float | None]] = []
        geom, _, obstacle = prediction.closest.partition("/")
        if (
            prediction.failure is FailureReason.PREDICTED_COLLISION
            and geom in _FINGER_GEOMS
            and obstacle.startswith(_NEIGHBOUR)
        ):
            detection = target.detection
            assert detection is not None
            across = width_across_fingers(
                spec, detection, self.robot.hsr.base_pose().yaw_rad
            )
            for margin in p.preshape_margins_m:
                narrow = across + 2.0 * margin
                if narrow < p.open_width_m - 0.005:
                    variants.append(
                        (
                            f"the hand pre-shaped, opened to {narrow * 100:.1f} cm",
                            0.0,
                            0.0,
                            narrow,
                        )
                    )
        elif (
            prediction.failure is FailureReason.PREDICTED_COLLISION
            and prediction.closest.endswith("/table")
            and not prediction.closest.startswith("fingers/")
            and " on the swing " not in prediction.message
            and " while the base " not in prediction.message
        ):
            height = self._grasp_point(spec, target, base)[2]
            for step in self.params.raise_steps_m:
                higher = self._grasp_point(spec, target, base + step)[2]
                if higher <= height + 1e-6:
                    break  # the object has no room higher up
                height = higher
                variants.append(
                    (f"the grasp raised {step * 100:.0f} cm", step, 0.0, None)
                )
            # The forearm's height over the table changes with the arm's stretch.
            variants += [
                (f"the base placed {back * 100:.0f} cm back", 0.0, back, None)
                for back in p.back_steps_m
            ]
        elif (
            prediction.failure is FailureReason.UNREACHABLE
            and prediction.message.startswith("the path ")
        ):
            variants = [
                (f"the base placed {back * 100:.0f} cm back", 0.0, back, None)
                for back in p.back_steps_m
            ]
        for change, rise, back, opening in variants:
            again = self._plan_one(
                spec, target, surface, base + rise, back, open_width_m=opening
            )
            if again[0].feasible:
                noted = dataclasses.replace(
                    again[0],
                    message=f"{again[0].message}; {change} "
                    f"(at first: {prediction.message})",
                )
                return noted, again[1]
        return first

    def _grasp_point(
        self, spec: ApproachSpec, target: Target, raise_m: float
    ) -> FloatArray:
        """The approach's grasp point for the target, (3,) in the world [m].

        Raised by ``raise_m``, but never nearer the object's top than _TOP_KEEP_M.
        """
        detection = target.detection
        assert detection is not None
        pose = self.robot.hsr.base_pose()
        rotation = grasp_rotation(spec, detection, pose.yaw_rad)
        grasp = grasp_point(
            spec, detection, np.array([pose.x_m, pose.y_m]), rotation[:, 2]
        )
        if raise_m > 0.0:
            top = detection.table_height_m + float(detection.box.size_m[2])
            grasp[2] = max(grasp[2], min(grasp[2] + raise_m, top - _TOP_KEEP_M))
        return grasp

    def _plan_one(
        self,
        spec: ApproachSpec,
        target: Target,
        surface: str,
        raise_m: float,
        back_m: float,
        *,
        open_width_m: float | None = None,
    ) -> tuple[ApproachPrediction, GraspPlan | None]:
        p = self.params
        hsr = self.robot.hsr
        detection = target.detection
        assert detection is not None
        pose = hsr.base_pose()
        rotation = grasp_rotation(spec, detection, pose.yaw_rad)
        axis = rotation[:, 2]
        grasp = self._grasp_point(spec, target, raise_m)
        inward = axis if spec.insert is InsertRule.APPROACH else _DOWN
        approach = grasp - spec.offset_m * inward
        forward = np.array([math.cos(pose.yaw_rad), math.sin(pose.yaw_rad), 0.0])
        pre_hand = approach - spec.pregrasp_back_m * forward
        pre_hand[2] += spec.pregrasp_up_m
        primitive = spec.primitive_for(surface)
        assert primitive is not None  # applicable() checked it

        def fail(
            reason: FailureReason,
            message: str,
            clearance: float = math.nan,
            at: str = "",
        ) -> tuple[ApproachPrediction, GraspPlan | None]:
            # With a pregrasp and a path, the plan exists and can still be run
            # (``enforce: false``, to measure the prediction against the outcome).
            made = None
            if "waypoints" in scope:
                made = GraspPlan(
                    target=target,
                    approach=spec,
                    orientation_world=rotation,
                    grasp_point_world=scope["grasp"],
                    approach_point_world=scope["approach"],
                    pregrasp=scope["pregrasp"],
                    pregrasp_name=scope["pregrasp_name"],
                    base_world=scope["base_goal"],
                    primitive=primitive,
                    path_world=scope["waypoints"],
                    pregrasp_via=scope["vias"],
                    open_width_m=open_width_m,
                )
            return (
                ApproachPrediction(
                    approach=spec.name,
                    feasible=False,
                    failure=reason,
                    message=message,
                    min_clearance_m=clearance,
                    closest=at,
                ),
                made,
            )

        # The surface's via until the swing check chooses (a plan that fails
        # before it is still run so with ``enforce: false``).
        scope: dict[str, Any] = {"vias": self._surface_vias(surface)}

        # 2. The pregrasp: arm only, the base where alignment left it.
        now = dict(hsr.joint_state().positions)
        now.update(
            dict(zip(BASE_JOINTS, (pose.x_m, pose.y_m, pose.yaw_rad), strict=True))
        )
        # The fingers open, as they are on the approach.
        now[GRIPPER_JOINT] = hsr.spec.gripper.angle_for_width(
            p.open_width_m if open_width_m is None else open_width_m
        )
        here = now
        base_goal, now = self._place_base(
            spec, target, now, approach, rotation, back_m=back_m, surface=surface
        )
        pregrasp: dict[str, float] | None = None
        pregrasp_name: str | None = None
        error_m = math.inf
        # Highest first: a hand well above the approach point swings in clear. Of
        # the solutions from the seeds, the one farthest from the joint limits.
        for up in (spec.pregrasp_up_m, 0.5 * spec.pregrasp_up_m, 0.0):
            hand = pre_hand + np.array([0.0, 0.0, up - spec.pregrasp_up_m])
            found, room, error_m = self._best_reach(spec, now, hand, rotation, False)
            if found is not None and room > p.limit_margin:
                pregrasp = {j: float(found[j]) for j in ARM_JOINTS}
                break
        if pregrasp is not None:
            start_positions = {**now, **pregrasp}
        elif (fallback := spec.pregrasp_for(surface)) is not None:
            pregrasp_name = fallback
            start_positions = {**now, **dict(hsr.configuration(fallback))}
        else:
            return fail(
                FailureReason.UNREACHABLE,
                f"no pregrasp: the hand cannot reach {np.round(pre_hand, 3).tolist()} "
                f"or below it in the approach's orientation "
                f"(error {error_m * 100:.1f} cm)",
            )
        kin = self.robot.kinematics
        start_hand = kin.frame_pose(GRASP_SITE, kin.configuration(start_positions))[
            :3, 3
        ]

        # 3-4. The primitive from the pregrasp hand to the approach point, then the
        # straight move in: the goals ``grasp`` will send, run by the server's
        # own control law on the kinematic model (world.wholebody.preview), so the
        # arm and the base are where the server will drive them.
        dmp = self.robot.library.primitive(primitive).subset(("x", "y", "z"))
        distance = float(np.linalg.norm(approach - start_hand))
        approach_goal = FollowMotionGoal(
            motion=DMPStepper(dmp),
            goal_world=approach,
            duration_s=max(p.min_approach_s, distance / p.approach_speed_mps),
            orientation_world=rotation,
            tolerance_m=p.tolerance_m,
            use_base=p.use_base,
        )
        offset = float(np.linalg.norm(grasp - approach))
        insert_goal = straight_move(
            grasp,
            duration_s=max(1.0, 1.875 * offset / p.insert_speed_mps),
            orientation_world=rotation,
            tolerance_m=p.tolerance_m,
            use_base=p.use_base,
        )
        previews = []
        state = dict(start_positions)
        for goal in (approach_goal, insert_goal):
            preview = self.robot.server.preview(goal, state)
            previews.append(preview)
            state = preview.positions(len(preview.states) - 1)
            if preview.outcome is not MotionOutcome.SUCCEEDED:
                break
        n_primitive = len(previews[0].states)
        waypoints = np.vstack([pv.grasp_points for pv in previews])
        scope.update(
            grasp=grasp,
            approach=approach,
            pregrasp=pregrasp,
            pregrasp_name=pregrasp_name,
            base_goal=base_goal,
            waypoints=waypoints,
        )
        total = sum(len(pv.states) for pv in previews)
        for k, preview in enumerate(previews):
            arm = [
                (at, joints)
                for at, joints in preview.pushed
                if any(j in ARM_JOINTS for j in joints)
            ]
            if arm:
                at, joints = arm[0]
                share = 100.0 * (n_primitive * k + at) / total
                point = preview.grasp_points[at]
                # On the robot the servo pushes on its stop: the joint's effort
                # rises to the safety stop (5 N m at the shoulder).
                return fail(
                    FailureReason.UNREACHABLE,
                    f"the path pushes {', '.join(joints)} on its limit at "
                    f"{share:.0f}% ({np.round(point, 3).tolist()})",
                )
            if preview.outcome is not MotionOutcome.SUCCEEDED:
                share = 100.0 * (n_primitive * k + len(preview.states)) / total
                point = preview.grasp_points[-1]
                return fail(
                    FailureReason.UNREACHABLE,
                    f"the path leaves the robot's reach at {share:.0f}% "
                    f"({np.round(point, 3).tolist()}: {preview.outcome.value}, "
                    f"{preview.message})",
                )

        # 5. The sweep along the path, every ``check_every`` control periods.
        stand = np.array([here[BASE_JOINTS[0]], here[BASE_JOINTS[1]]])
        obstacles = self._obstacles(target, detection, forward, stand)
        worst = (math.inf, "")
        geoms = self._collision.geom_names
        checked = [(0, k) for k in range(0, n_primitive, p.check_every)] + [
            (1, k) for k in range(0, len(previews[1].states), p.check_every)
        ]
        checked += [(1, len(previews[1].states) - 1)]
        for part, k in checked:
            preview = previews[part]
            there = preview.positions(k)
            share = 100.0 * (part * n_primitive + k) / (total - 1)
            point = preview.grasp_points[k]
            pinned = self._at_limit(there)
            if pinned is not None:
                return fail(
                    FailureReason.UNREACHABLE,
                    f"the path needs {pinned} at its limit at {share:.0f}% "
                    f"({np.round(point, 3).tolist()})",
                )
            # On the straight move in the hand is meant to be at the object: the
            # fitted box is a hull (a bowl's hollow, the space around a handle), so
            # only the primitive's part of the path is checked against it.
            skip = [f"{g}/object" for g in geoms] if part == 1 else []
            # Pairs farther than both their margin and the worst clearance so far
            # can change neither the verdict nor the worst: the broad phase leaves
            # them out (the same clearances otherwise).
            above = {
                ob.name: max(
                    worst[0],
                    p.table_margin_m if ob.name == "table" else p.object_margin_m,
                )
                for ob in obstacles
            }
            for c in self._collision.clearances(
                there, obstacles, skip=skip, above=above
            ):
                margin = (
                    p.table_margin_m if c.obstacle == "table" else p.object_margin_m
                )
                if c.distance_m < worst[0]:
                    worst = (c.distance_m, f"{c.geom}/{c.obstacle}")
                if c.distance_m < margin:
                    return fail(
                        FailureReason.PREDICTED_COLLISION,
                        f"{c.geom} meets the {c.obstacle} at {share:.0f}% of the path "
                        f"(clearance {c.distance_m * 100:.1f} cm)",
                        c.distance_m,
                        f"{c.geom}/{c.obstacle}",
                    )
        state = {**start_positions, **state}
        # 6. Closing: the parallelogram fingers swing forward along the approach
        # axis as they close on the object; raise the grasp until they clear the
        # table, within the object's height.
        closed = dict(state)
        width = width_across_fingers(spec, detection, pose.yaw_rad)
        closed[GRIPPER_JOINT] = hsr.spec.gripper.angle_for_width(
            max(width - p.closing_squeeze_m, 0.0)
        )
        table_only = [ob for ob in obstacles if ob.name == "table"]
        fingers = [g for g in self._collision.geom_names if g not in _FINGER_GEOMS]
        tips = min(
            c.distance_m
            for c in self._collision.clearances(closed, table_only, skip=fingers)
        )
        # The reach check leaves the hand up to tolerance_m off the grasp point;
        # the hand goes to the point itself, so the tips are measured from there.
        hand_z = kin.frame_pose(GRASP_SITE, kin.configuration(closed))[2, 3]
        tips -= float(hand_z - grasp[2])
        if tips < p.closing_clearance_m:
            rise = p.closing_clearance_m - tips
            top = detection.table_height_m + float(detection.box.size_m[2])
            # Raised, the fingertips are closing_clearance_m above the table:
            # their pads must still reach min_pinch_m down the object's side.
            tips_height = detection.table_height_m + p.closing_clearance_m
            if tips_height > top - p.min_pinch_m:
                return fail(
                    FailureReason.PREDICTED_COLLISION,
                    f"the closing fingers meet the table (clearance "
                    f"{tips * 100:.1f} cm) and the object is too low to grasp higher",
                    tips,
                    "fingers/table",
                )
            grasp = grasp + np.array([0.0, 0.0, rise])
            approach = approach + np.array([0.0, 0.0, rise])
            waypoints = waypoints.copy()
            waypoints[n_primitive:, 2] += rise
        # 7. The swing to the pregrasp, which happens first: the base drives with
        # the arm as it is, then the arm's joints move on one profile.
        vias, swing, hit = self._swing(here, now, start_positions, surface, obstacles)
        scope["vias"] = vias
        if hit is not None:
            clearance, where = hit
            return fail(
                FailureReason.PREDICTED_COLLISION,
                f"{clearance.geom} meets the {clearance.obstacle} {where} "
                f"(clearance {clearance.distance_m * 100:.1f} cm)",
                clearance.distance_m,
                f"{clearance.geom}/{clearance.obstacle}",
            )
        prediction = ApproachPrediction(
            approach=spec.name,
            feasible=True,
            failure=None,
            message=f"clear by {worst[0] * 100:.1f} cm ({worst[1]})"
            + (f"; {swing}" if swing else ""),
            min_clearance_m=worst[0],
            closest=worst[1],
        )
        plan = GraspPlan(
            target=target,
            approach=spec,
            orientation_world=rotation,
            grasp_point_world=grasp,
            approach_point_world=approach,
            pregrasp=pregrasp,
            pregrasp_name=pregrasp_name,
            base_world=base_goal,
            primitive=primitive,
            path_world=waypoints,
            pregrasp_via=vias,
            swing=swing,
            open_width_m=open_width_m,
        )
        return prediction, plan

    def _swing(
        self,
        here: Mapping[str, float],
        moved: Mapping[str, float],
        pregrasp: Mapping[str, float],
        surface: str,
        obstacles: Sequence[Obstacle],
    ) -> tuple[
        tuple[tuple[str, Mapping[str, float]], ...], str, tuple[Clearance, str] | None
    ]:
        """The vias of a swing to ``pregrasp`` that meets no obstacle.

        The base drives from ``here`` to ``moved`` with the arm as it is; then the
        arm's joints move on one profile (a straight line in joint space) through
        the surface's via to the pregrasp. When that meets an obstacle, the lift
        is raised first to the pregrasp's height, and then, failing that, the arm
        swings to the pregrasp ``swing_above_m`` higher and the lift lowers it.

        Returns:
            The vias (the surface's when no swing is clear), what was changed
            (``""``: nothing), and the first obstacle met with where (``None``
            when a swing is clear).
        """
        p = self.params
        hsr = self.robot.hsr
        first = self._surface_vias(surface)
        if p.swing_step_rad <= 0.0:
            return first, "", None
        hit = self._segment_hit(here, moved, obstacles)
        if hit is not None:
            return first, "", (hit[0], f"while the base drives in ({hit[1]:.0f}%)")
        goal = {j: float(pregrasp[j]) for j in ARM_JOINTS}
        tucked = hsr.configuration(p.swing_via)
        carry = {j: float(tucked[j]) for j in ARM_JOINTS}
        lift = "arm_lift_joint"
        low, high = hsr.joint_limits(lift)
        top = high - p.limit_margin * (high - low)
        candidates: list[tuple[str, tuple[tuple[str, Mapping[str, float]], ...]]] = [
            ("", first)
        ]
        raised = {**carry, lift: goal[lift]}
        candidates.append(("the arm raised first", (*first, ("arm_raised", raised))))
        above = min(top, goal[lift] + p.swing_above_m)
        if above > goal[lift] + 0.01:
            up = {**carry, lift: above}
            down = {**goal, lift: above}
            rise = (above - goal[lift]) * 100
            candidates.append(
                (
                    f"the hand lowered onto the pregrasp from {rise:.0f} cm",
                    (*first, ("arm_raised", up), ("above_pregrasp", down)),
                )
            )
        met: tuple[Clearance, str] | None = None
        for change, vias in candidates:
            state: Mapping[str, float] = moved
            found = None
            for leg, config in (*vias, ("the pregrasp", goal)):
                after = {**state, **config}
                hit = self._segment_hit(state, after, obstacles)
                if hit is not None:
                    found = (
                        hit[0],
                        f"on the swing to the pregrasp ({hit[1]:.0f}% of the move "
                        f"to {leg})",
                    )
                    break
                state = after
            if found is None:
                return vias, change, None
            met = met or found
        return first, "", met

    def _surface_vias(
        self, surface: str
    ) -> tuple[tuple[str, Mapping[str, float]], ...]:
        """The surface's via (``high_via``, ``low_via``) with its arm positions."""
        name = self.params.low_via if surface == "low" else self.params.high_via
        if name is None:
            return ()
        via = self.robot.hsr.configuration(name)
        return ((name, {j: float(via[j]) for j in ARM_JOINTS}),)

    def _segment_hit(
        self,
        start: Mapping[str, float],
        end: Mapping[str, float],
        obstacles: Sequence[Obstacle],
    ) -> tuple[Clearance, float] | None:
        """The first clearance under its margin on the straight joint move.

        Checked every ``swing_step_rad`` of the largest joint motion, the end
        included, the start not. Returns the clearance and where [% of the move].
        """
        p = self.params
        joints = [j for j in end if abs(end[j] - start[j]) > 1e-9]
        if not joints:
            return None
        span = max(abs(end[j] - start[j]) for j in joints)
        n = max(1, math.ceil(span / p.swing_step_rad))
        for k in range(1, n + 1):
            s = k / n
            state = {**start, **{j: start[j] + s * (end[j] - start[j]) for j in joints}}
            above = dict.fromkeys((ob.name for ob in obstacles), p.swing_margin_m)
            for c in self._collision.clearances(state, obstacles, above=above):
                if c.distance_m < p.swing_margin_m:
                    return c, 100.0 * s
        return None

    def _place_base(
        self,
        spec: ApproachSpec,
        target: Target,
        now: dict[str, float],
        approach: FloatArray,
        rotation: FloatArray,
        *,
        back_m: float,
        surface: str,
    ) -> tuple[tuple[float, float, float] | None, dict[str, float]]:
        """Where the base should stand for the arm to reach the approach point.

        The whole-body reach check (base x-y free) from the approach's seeds; the
        base never comes nearer the seen edge than ``min_edge_distance_m``, then
        stands ``back_m`` further back along the heading; it never turns, and
        stays where it is when the move would be small.
        """
        p = self.params
        best, _room, _error = self._best_reach(spec, now, approach, rotation, True)
        if best is None:
            return None, now
        yaw = now[BASE_JOINTS[2]]
        heading = np.array([math.cos(yaw), math.sin(yaw)])
        xy = np.array([best[BASE_JOINTS[0]], best[BASE_JOINTS[1]]])
        if target.near_edge_world is not None:
            edge = float(heading @ (np.asarray(target.near_edge_world[:2]) - xy))
            keep = (
                p.low_min_edge_distance_m if surface == "low" else p.min_edge_distance_m
            )
            if edge < keep:
                xy = xy - (keep - edge) * heading
        xy = xy - back_m * heading
        here = np.array([now[BASE_JOINTS[0]], now[BASE_JOINTS[1]]])
        if float(np.linalg.norm(xy - here)) < p.min_base_move_m:
            return None, now
        moved = dict(now)
        moved[BASE_JOINTS[0]], moved[BASE_JOINTS[1]] = float(xy[0]), float(xy[1])
        return (float(xy[0]), float(xy[1]), yaw), moved

    def _best_reach(
        self,
        spec: ApproachSpec,
        now: Mapping[str, float],
        point: FloatArray,
        rotation: FloatArray,
        use_base: bool,
    ) -> tuple[Mapping[str, float] | None, float, float]:
        """The reach check from the current pose and the approach's seeds.

        Returns:
            The solution that reaches ``point`` in ``rotation`` farthest from the
            joint limits (``None``: none does), its room (:meth:`_room`), and the
            last search's position error [m].
        """
        reach = self.robot.server.reach_check
        best: Mapping[str, float] | None = None
        best_room = -math.inf
        error_m = math.inf
        for seed in ({}, *_PREGRASP_SEEDS.get(spec.orientation.value, ())):
            found = reach.check(
                {**now, **seed},
                point,
                orientation_world=rotation,
                use_base=use_base,
                tolerance_m=self.params.tolerance_m,
            )
            error_m = found.error_m
            if not (found.reachable and self._holds(found.positions, now, rotation)):
                continue
            room = self._room({**now, **found.positions})
            if room > best_room:
                best, best_room = found.positions, room
        return best, best_room, error_m

    def _room(self, positions: Mapping[str, float]) -> float:
        """The smallest distance of an arm joint from a limit (share of its range)."""
        hsr = self.robot.hsr
        room = math.inf
        for joint in ARM_JOINTS:
            low, high = hsr.joint_limits(joint)
            if math.isfinite(low) and math.isfinite(high):
                q = positions[joint]
                room = min(room, (q - low) / (high - low), (high - q) / (high - low))
        return room

    def _at_limit(self, positions: Mapping[str, float]) -> str | None:
        """The lift or the shoulder, if at an end of its range.

        The lift within ``limit_margin`` of its range's ends: pushed on its stop
        it carries the arm's weight there, and its effort trips the safety stop.
        The shoulder (``arm_flex_joint``) where the server stops it, within its
        joint-limit margin (and 3 mrad): the arm straight up held there, its
        effort passed the 5 N m stop in every one of the dining table's cookies
        boxes planned with the base 0.33 m from the edge (seeds 100, 101, 105).
        The wrist's and the roll's limits are reached harmlessly.
        """
        hsr = self.robot.hsr
        low, high = hsr.joint_limits("arm_lift_joint")
        margin = self.params.limit_margin * (high - low)
        if not low + margin <= positions["arm_lift_joint"] <= high - margin:
            return "arm_lift_joint"
        low, high = hsr.joint_limits("arm_flex_joint")
        margin = self.robot.server.params.joint_limit_margin + 0.003
        if not low + margin <= positions["arm_flex_joint"] <= high - margin:
            return "arm_flex_joint"
        return None

    def _holds(
        self,
        positions: Mapping[str, float],
        now: Mapping[str, float],
        rotation: FloatArray,
    ) -> bool:
        kin = self.robot.kinematics
        T = kin.frame_pose(GRASP_SITE, kin.configuration({**now, **positions}))
        angle = float(np.linalg.norm(rotation_error(rotation, T[:3, :3])))
        return math.degrees(angle) <= self.params.orientation_tolerance_deg

    def _obstacles(
        self,
        target: Target,
        detection: Detection,
        forward: FloatArray,
        stand: FloatArray,
    ) -> list[Obstacle]:
        """The perceived table top (a slab), the object's and its neighbours' boxes.

        The slab is ``_SLAB_M`` thick below the detected top, ``table_depth_m`` deep
        from the seen near edge and 2 m wide: the robot sees the top, not the
        table's extent. When the edge was not seen (the top runs off the bottom of
        the image: the edge is nearer than anything in view, as at the coffee
        table), the slab starts ``unseen_edge_m`` ahead of ``stand``, where the
        plan puts the base (x, y): at its front.
        """
        p = self.params
        top = target.table_height_m
        thickness = _SLAB_M
        if target.near_edge_world is not None:
            edge = np.asarray(target.near_edge_world, dtype=np.float64)
        else:
            edge = np.array([stand[0], stand[1], top]) + p.unseen_edge_m * forward
        yaw = math.atan2(forward[1], forward[0])
        centre = edge + 0.5 * p.table_depth_m * forward
        centre = np.array([centre[0], centre[1], top - 0.5 * thickness])
        table = box_obstacle(
            "table", centre, np.array([p.table_depth_m, 2.0, thickness]), yaw
        )
        box = detection.box
        obj = box_obstacle(
            "object",
            np.asarray(box.center_world),
            np.asarray(box.size_m),
            float(box.yaw_rad),
        )
        # The other objects seen on the surface (a room's clutter) are obstacles
        # along the whole path, the move in too.
        neighbours = [
            box_obstacle(
                f"{_NEIGHBOUR}{k}",
                np.asarray(o.center_world),
                np.asarray(o.size_m),
                float(o.yaw_rad),
            )
            for k, o in enumerate(detection.others)
        ]
        felt = self._felt_obstacle()
        return [table, obj, *neighbours] + ([] if felt is None else [felt])

    def _felt_obstacle(self) -> Obstacle | None:
        """The cube around where the hand felt the latest collision, if any."""
        size = self.params.felt_obstacle_m
        if size <= 0.0 or not self.has("failure"):
            return None
        failure = self.read("failure", Failure)
        facts = failure.facts
        if failure.reason is not FailureReason.COLLISION or "hand_x_m" not in facts:
            return None
        centre = np.array(
            [
                float(facts["hand_x_m"]),
                float(facts["hand_y_m"]),
                float(facts["hand_z_m"]),
            ]
        )
        return box_obstacle("felt", centre, np.full(3, size), 0.0)
