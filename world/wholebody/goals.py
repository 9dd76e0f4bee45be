"""Goals, feedback and results of the whole-body action server.

Like a ROS action: a client sends one of the goal values below, reads
:class:`MotionFeedback` while it runs and gets a :class:`MotionResult` with a typed
:class:`MotionOutcome` when it ends.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from world.wholebody.motion import MotionSource

__all__ = (
    "ArmConfigurationGoal",
    "BasePathGoal",
    "BasePoseGoal",
    "FeedbackLog",
    "FollowMotionGoal",
    "Goal",
    "GoalState",
    "MotionFeedback",
    "MotionOutcome",
    "MotionResult",
)

FloatArray = NDArray[np.float64]


class MotionOutcome(enum.StrEnum):
    """Why a goal ended."""

    #: The goal was reached within its tolerance.
    SUCCEEDED = "succeeded"
    #: A robot link pressed on the environment harder than the safety threshold:
    #: the robot stopped (a safety stop, as on the real robot).
    COLLISION = "collision"
    #: The goal did not finish within its sim-time budget.
    TIMEOUT = "timeout"
    #: The executed grasp point fell too far behind the planned one, or the base
    #: strayed too far from its path.
    TRACKING_ERROR = "tracking_error"
    #: A joint sat at its position limit while the goal still needed it to move.
    JOINT_LIMIT = "joint_limit"
    #: The goal is outside what the robot can reach (checked before moving, and
    #: when progress stalls).
    UNREACHABLE = "unreachable"
    #: The client cancelled the goal, or a new goal replaced it.
    PREEMPTED = "preempted"


class GoalState(enum.StrEnum):
    """Where a goal is in its life."""

    IDLE = "idle"
    ACTIVE = "active"
    DONE = "done"


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class FollowMotionGoal:
    """Move the grasp point along a motion to a position in the world frame.

    The motion is stepped in the base frame frozen at the goal's start (as the
    original implementation froze its DMP rollout in the odometry frame): its start
    is the grasp point there, its goal ``goal_world`` expressed there. The grasp
    orientation is held at ``orientation_world`` as well as the 5-joint arm allows.

    Attributes:
        motion: the motion (any :class:`world.wholebody.motion.MotionSource`, e.g. a DMP
            stepper); restarted by the server.
        goal_world: target grasp-point position in the world frame, (3,) [m].
        duration_s: nominal duration of the motion [s].
        orientation_world: grasp orientation as a rotation matrix (3, 3) in the
            world frame; ``None`` holds the orientation at the start.
        tolerance_m: success when the grasp point is this close to the goal.
        timeout_s: sim-time budget [s]; ``None`` means twice the duration plus the
            server's settle time.
        tracking_limit_m: abort when executed and planned positions differ by more.
        use_base: allow the base to join when the arm nears singularity (eq. 3-5);
            ``False`` keeps the base still (arm only).
        stop_at_contact_N: a guarded move: the goal succeeds where the wrist
            force has changed by more than this since the start [N] (what is held
            now stands on something), before the goal is reached; ``None`` runs to
            the goal. Keep it below the safety stop's wrist limit.
    """

    motion: MotionSource
    goal_world: FloatArray
    duration_s: float
    orientation_world: FloatArray | None = None
    tolerance_m: float = 0.01
    timeout_s: float | None = None
    tracking_limit_m: float = 0.08
    use_base: bool = True
    stop_at_contact_N: float | None = None

    def __post_init__(self) -> None:
        """Validate shapes and ranges."""
        if self.stop_at_contact_N is not None and not (
            math.isfinite(self.stop_at_contact_N) and self.stop_at_contact_N > 0.0
        ):
            raise ValueError(
                f"stop_at_contact_N must be a positive number, got "
                f"{self.stop_at_contact_N}"
            )
        goal = np.asarray(self.goal_world, dtype=np.float64).reshape(-1)
        if goal.shape != (3,) or not np.all(np.isfinite(goal)):
            raise ValueError(f"goal_world must be 3 finite numbers, got {goal}")
        object.__setattr__(self, "goal_world", goal)
        if self.orientation_world is not None:
            rot = np.asarray(self.orientation_world, dtype=np.float64)
            if rot.shape != (3, 3):
                raise ValueError("orientation_world must be a (3, 3) rotation matrix")
            object.__setattr__(self, "orientation_world", rot)
        if self.duration_s <= 0.0 or self.tolerance_m <= 0.0:
            raise ValueError("duration_s and tolerance_m must be positive")
        if self.motion.n_dims != 3:
            raise ValueError(
                f"the motion steps {self.motion.n_dims} dimensions; the server "
                "follows a 3-D position (use dmp.subset(('x', 'y', 'z')))"
            )


@dataclass(frozen=True, slots=True, kw_only=True)
class ArmConfigurationGoal:
    """Move the arm (and head, if named) to joint positions.

    Attributes:
        positions: joint name -> target [m or rad].
        name: the configuration's name, for feedback and messages.
        tolerance: success when every joint is this close [m or rad].
        timeout_s: sim-time budget [s].
    """

    positions: Mapping[str, float]
    name: str = "configuration"
    tolerance: float = 0.01
    timeout_s: float = 20.0


@dataclass(frozen=True, slots=True, kw_only=True)
class BasePoseGoal:
    """Drive the base to a pose in the world (odometry) frame.

    Attributes:
        x_m, y_m: target position of ``base_link`` [m].
        yaw_rad: target heading [rad].
        tolerance_m: position tolerance [m].
        tolerance_rad: heading tolerance [rad].
        timeout_s: sim-time budget [s].
    """

    x_m: float
    y_m: float
    yaw_rad: float
    tolerance_m: float = 0.01
    tolerance_rad: float = 0.02
    timeout_s: float = 30.0


@dataclass(frozen=True, slots=True, kw_only=True)
class BasePathGoal:
    """Drive the base along a path of waypoints in the world (odometry) frame.

    The base follows the polyline through the waypoints (pure pursuit,
    :mod:`world.wholebody.base_path`) without stopping at the intermediate ones,
    slows to stop at the last one and turns to ``yaw_rad`` there. A navigation
    planner's path fits as it is: consecutive repeated waypoints are skipped.

    Attributes:
        waypoints_xy_m: the path's waypoints ``(x, y)`` of ``base_link`` [m], at
            least two: the first where the path starts (where the base is), the
            last the goal position.
        yaw_rad: heading at the goal [rad].
        lookahead_m: the carrot is this far ahead along the path of the base's
            projection on it [m]; longer is smoother and cuts corners more (a
            90-degree corner by about 0.3 x ``lookahead_m``; much below 0.15 m
            the acceleration limit swings the base wide instead:
            docs/wholebody.md); the last ``lookahead_m`` is driven as a base
            pose goal, turning to ``yaw_rad``.
        max_speed_mps: cap on the base's speed [m/s]; ``None`` (or more than the
            robot file's ``base.max_linear_speed_mps``) drives at the robot's limit.
        tolerance_m: position tolerance at the goal [m].
        tolerance_rad: heading tolerance at the goal [rad].
        timeout_s: sim-time budget [s]; ``None`` means twice the path's length at
            the speed limit plus 15 s (to turn and settle at the ends).
        tracking_limit_m: abort when the base is farther than this from the path [m].
        face_travel: turn the base to face the direction of travel while driving
            (the base laser looks forward), then to ``yaw_rad`` at the goal;
            ``False`` turns it towards ``yaw_rad`` from the start.
    """

    waypoints_xy_m: tuple[tuple[float, float], ...]
    yaw_rad: float
    lookahead_m: float = 0.2
    max_speed_mps: float | None = None
    tolerance_m: float = 0.01
    tolerance_rad: float = 0.02
    timeout_s: float | None = None
    tracking_limit_m: float = 0.25
    face_travel: bool = True

    def __post_init__(self) -> None:
        """Validate the waypoints and ranges; store the waypoints as float pairs.

        Raises:
            ValueError: fewer than two waypoints, a waypoint that is not two finite
                numbers, or a tolerance, limit or time that is not positive.
        """
        try:
            points = tuple((float(x), float(y)) for x, y in self.waypoints_xy_m)
        except (TypeError, ValueError):
            raise ValueError(
                f"waypoints_xy_m must be (x, y) pairs, got {self.waypoints_xy_m!r}"
            ) from None
        if len(points) < 2:
            raise ValueError(
                f"waypoints_xy_m needs at least 2 waypoints (the path's start and "
                f"its goal), got {len(points)}"
            )
        bad = [k for k, p in enumerate(points) if not all(map(math.isfinite, p))]
        if bad:
            raise ValueError(
                f"waypoints_xy_m[{bad[0]}] is not finite: {points[bad[0]]}"
            )
        object.__setattr__(self, "waypoints_xy_m", points)
        if not math.isfinite(self.yaw_rad):
            raise ValueError(f"yaw_rad must be finite, got {self.yaw_rad}")
        positive = {
            "lookahead_m": self.lookahead_m,
            "tolerance_m": self.tolerance_m,
            "tolerance_rad": self.tolerance_rad,
            "tracking_limit_m": self.tracking_limit_m,
            "max_speed_mps": self.max_speed_mps,
            "timeout_s": self.timeout_s,
        }
        for name, value in positive.items():
            if value is not None and not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} must be a positive number, got {value}")


Goal = FollowMotionGoal | ArmConfigurationGoal | BasePoseGoal | BasePathGoal


@dataclass(frozen=True, slots=True, kw_only=True)
class MotionFeedback:
    """One control step of the running goal, for logging.

    Attributes:
        time_s: sim time [s].
        planned_world: planned grasp-point position (3,) [m] (the goal's target
            for configuration and base pose goals; the carrot ``(x, y, 0)`` for
            base path goals).
        executed_world: the grasp point's position (3,) [m] (``base_link``'s
            ``(x, y, 0)`` for base goals).
        m_cap: the arm's capability coefficient in [0, 1] (eq. 3).
        sigma_min: smallest singular value of the arm's position Jacobian.
        base_velocity: commanded base velocity (vx, vy, wz) in the base frame.
        phase: the motion's phase (1 at the start, towards 0), or 0; of a base
            path goal, the fraction of the path still ahead.
        cross_track_m: of a base path goal, the base's distance from the path [m];
            NaN for the other goals.
    """

    time_s: float
    planned_world: FloatArray
    executed_world: FloatArray
    m_cap: float
    sigma_min: float
    base_velocity: FloatArray
    phase: float
    cross_track_m: float = math.nan


#: One period's numbers as the control loop logs them: time, planned, executed,
#: m_cap, sigma_min, base velocity, phase, cross-track, and the joint reading the
#: grasp point is located from on read (then planned and executed are ``None``).
_Entry = tuple[
    float,
    "FloatArray | None",
    "FloatArray | None",
    float,
    float,
    FloatArray,
    float,
    float,
    "tuple[Callable[[FloatArray], FloatArray], FloatArray] | None",
]


class FeedbackLog:
    """A goal's feedback history: one entry per control period, made on read.

    The control loop appends each period's numbers (a tuple, its arrays copied);
    the :class:`MotionFeedback` values are made the first time someone reads them
    (the server's ``feedback`` and ``feedback_history``, a result's ``feedback``,
    the Rerun trace), once each, so a later read gives the same objects. A
    campaign's trials read none: their control loop makes no feedback objects.

    A goal that logs the grasp point only as feedback (an arm configuration goal)
    may log the joint reading and the function that locates the point
    (:meth:`append_located`): the point is computed on read, the same chain on
    the same reading, so the same numbers as computing it in the period.
    """

    __slots__ = ("_built", "_entries")

    def __init__(self) -> None:
        self._entries: list[_Entry] = []
        self._built: list[MotionFeedback] = []

    def __len__(self) -> int:
        return len(self._entries)

    def append(  # noqa: PLR0917 - one period's numbers, in their order
        self,
        time_s: float,
        planned_world: FloatArray,
        executed_world: FloatArray,
        m_cap: float,
        sigma_min: float,
        base_velocity: FloatArray,
        phase: float,
        cross_track_m: float = math.nan,
    ) -> None:
        """Log a period: the fields of :class:`MotionFeedback`, in its order.

        ``planned_world`` and ``executed_world`` are copied; ``base_velocity``
        is kept as given (the robot's command reading is already a copy).
        """
        self._entries.append(
            (
                time_s,
                planned_world.copy(),
                executed_world.copy(),
                m_cap,
                sigma_min,
                base_velocity,
                phase,
                cross_track_m,
                None,
            )
        )

    def append_located(
        self,
        time_s: float,
        locate: Callable[[FloatArray], FloatArray],
        joints: FloatArray,
        base_velocity: FloatArray,
    ) -> None:
        """Log a period whose planned and executed point is the grasp point.

        Args:
            time_s: sim time [s].
            locate: the grasp point's pose (4, 4) from a joint reading.
            joints: the period's joint reading (kept, not copied: the caller
                reads a new array each period).
            base_velocity: the commanded base velocity (vx, vy, wz).
        """
        self._entries.append(
            (
                time_s,
                None,
                None,
                1.0,
                math.nan,
                base_velocity,
                0.0,
                math.nan,
                (locate, joints),
            )
        )

    def last(self) -> MotionFeedback | None:
        """The latest feedback, or ``None`` before the first period."""
        if not self._entries:
            return None
        self._build(len(self._entries))
        return self._built[-1]

    def entries(self) -> tuple[MotionFeedback, ...]:
        """Every feedback, in order."""
        self._build(len(self._entries))
        return tuple(self._built)

    def _build(self, count: int) -> None:
        for entry in self._entries[len(self._built) : count]:
            time_s, planned, executed, m_cap, sigma, velocity, phase, cross, at = entry
            if at is not None:
                locate, joints = at
                point = locate(joints)[:3, 3]
                planned, executed = point.copy(), point.copy()
            assert planned is not None and executed is not None
            self._built.append(
                MotionFeedback(
                    time_s=time_s,
                    planned_world=planned,
                    executed_world=executed,
                    m_cap=m_cap,
                    sigma_min=sigma,
                    base_velocity=velocity,
                    phase=phase,
                    cross_track_m=cross,
                )
            )


@dataclass(frozen=True, slots=True, kw_only=True)
class MotionResult:
    """How a goal ended.

    Attributes:
        outcome: the typed reason.
        message: the measured facts, one sentence.
        time_s: sim time at the end [s].
        error_m: final distance of the grasp point (or base) from the goal [m].
        base_travel_m: distance the base travelled during the goal [m].
        log: the goal's feedback history (read it as :attr:`feedback`).
    """

    outcome: MotionOutcome
    message: str
    time_s: float
    error_m: float
    base_travel_m: float
    log: FeedbackLog = field(default_factory=FeedbackLog, repr=False, compare=False)

    @property
    def feedback(self) -> tuple[MotionFeedback, ...]:
        """Every feedback of the goal, in order (made on first read)."""
        return self.log.entries()

    @property
    def succeeded(self) -> bool:
        """Whether the goal was reached."""
        return self.outcome is MotionOutcome.SUCCEEDED
