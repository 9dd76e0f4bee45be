"""``move_to``: drive the base to a named place of the room, around the furniture.

The robot's map of the room (:class:`world.navigation.RoomMap`: the furniture's
footprints and the walls, with its named places) gets the returns of one base
laser scan added (what the map does not know: an object on the floor, a chair
pushed out), then :func:`world.navigation.plan_path` finds a path for the base,
kept ``robot_radius_m`` (the base disc with the arm tucked over it, plus the
grid's slack) off everything, and the whole-body server drives it
(:class:`world.wholebody.BasePathGoal`, facing the way it drives so that the laser
looks ahead). While it drives, every tick the skill checks the latest scan: a
return on the path ahead (within ``robot_radius_m`` of the next
``watch_ahead_m`` of it) that the map does not explain stops the base, and the
path is planned again with the new returns, at most ``replans`` times.

Fails with ``path_blocked`` when no path is found (the message names why: the
start or the goal is blocked, or no way through), or the path stays blocked;
with the server's reason when the drive fails (``collision`` when the bumper
stops it, ``tracking_error``, ``timeout``).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from py_trees.common import Status

from common import SPEC_CONFIG, InputError
from skills.context import RobotHandles, SkillContext
from skills.errors import SkillInputError, SkillSetupError
from skills.failure import FailureReason
from skills.outcomes import failure_reason
from skills.skill import Skill
from world.navigation import NoPath, PathPlan, RoomMap, plan_path
from world.navigation.planner import PlannerParams
from world.wholebody.goals import BasePathGoal, GoalState

__all__ = ("MoveTo", "MoveToParams")

#: A laser return this near mapped furniture is the furniture's [m]: a cell's
#: diagonal (0.07 m) and three times the range noise.
_KNOWN_WITHIN_M = 0.10
#: After a stop for a blocked path the base counts as still below this [m/s] ...
_STILL_MPS = 0.01
#: ... and the skill waits this long besides before it plans again [s]: what
#: the hand carries swings after the stop, and the next goal's safety stop
#: takes the wrist force at its start as its reference.
_PAUSE_S = 0.5


@dataclass(frozen=True, slots=True, kw_only=True)
class MoveToParams:
    """Parameters of ``move_to``.

    Attributes:
        place: a named place of the room map (``start``, a surface's name, or
            one of the scene's ``places``).
        pose: ``(x [m], y [m], yaw [deg])`` in the world: the goal instead of
            ``place`` when given.
        robot_radius_m: the clearance the path keeps from everything [m]: the
            base disc's 0.219 m, the tucked arm and the grid's cell diagonal.
        margin_m: more clearance where the path has room for it [m].
        planner: the path search's settings.
        lookahead_m: the path follower's lookahead [m].
        max_speed_mps: cap on the base's speed [m/s] (``None``: the robot's).
        tolerance_m, tolerance_rad: how close to the place is there.
        laser: add the base laser's returns to the map and watch them.
        watch_ahead_m: the stretch of the remaining path watched [m].
        min_blocking_returns: returns on the path ahead that block it.
        replans: plans after the first when the path is blocked.
    """

    __pydantic_config__ = SPEC_CONFIG
    place: str = "start"
    pose: tuple[float, float, float] | None = None
    robot_radius_m: float = 0.30
    margin_m: float = 0.08
    planner: PlannerParams = field(default_factory=PlannerParams)
    lookahead_m: float = 0.2
    max_speed_mps: float | None = None
    tolerance_m: float = 0.02
    tolerance_rad: float = 0.02
    laser: bool = True
    watch_ahead_m: float = 0.8
    min_blocking_returns: int = 3
    replans: int = 2

    def __post_init__(self) -> None:
        """Validate ranges."""
        if self.robot_radius_m <= 0.2 or self.margin_m < 0.0:
            raise ValueError("need robot_radius_m > 0.2 (the base) and margin_m >= 0")
        if self.watch_ahead_m <= 0.0 or self.min_blocking_returns < 1:
            raise ValueError("need watch_ahead_m > 0 and min_blocking_returns >= 1")
        if self.replans < 0:
            raise ValueError("replans must be >= 0")


class MoveTo(Skill[MoveToParams]):
    """Plan a path on the room map and drive it, replanning around new obstacles."""

    Params = MoveToParams
    REPR_PARAMS = ("place", "pose")

    def on_setup(self, context: SkillContext) -> None:
        """Take the robot and its room map; the place must be on it."""
        self._robot: RobotHandles = context.require_robot(self.name)
        room = self._robot.room_map
        if room is None:
            raise SkillSetupError(self.name, "needs the robot's room map")
        self._map: RoomMap = room
        place = self.params.place
        if self.params.pose is None and place not in room.places:
            raise SkillInputError(
                self.name,
                InputError(
                    f"unknown place {place!r} in the map of {room.name!r}",
                    choices=tuple(room.places),
                    fix="Name a surface of the scene, start, or one of its places",
                ),
            )
        self._plan: PathPlan | None = None
        self._replans = 0
        self._driving = False

    def _goal_pose(self) -> tuple[float, float, float]:
        """The goal (x, y, yaw [rad])."""
        if self.params.pose is not None:
            x, y, yaw_deg = self.params.pose
            return float(x), float(y), math.radians(yaw_deg)
        p = self._map.places[self.params.place]
        return p.x_m, p.y_m, math.radians(p.yaw_deg)

    def initialise(self) -> None:
        """Plan and start driving (a failure to plan is reported on the tick)."""
        self._replans = 0
        self._driving = False
        self._stopped_s: float | None = None
        self._no_path = self._start_drive()

    def _start_drive(self) -> str | None:
        """Plan and send the drive; why not (no path), or ``None``."""
        hsr = self._robot.hsr
        pose = hsr.base_pose()
        x, y, yaw = self._goal_pose()
        grid = self._map.grid
        if self.params.laser:
            grid = grid.with_points(hsr.laser_scan().points_world())
        outcome = plan_path(
            grid,
            (pose.x_m, pose.y_m),
            (x, y),
            robot_radius_m=self.params.robot_radius_m,
            margin_m=self.params.margin_m,
            params=self.params.planner,
        )
        if isinstance(outcome, NoPath):
            return f"no path to {self._where()}: {outcome.message}"
        self._plan = outcome
        waypoints = tuple((float(a), float(b)) for a, b in outcome.waypoints_xy)
        if len(waypoints) < 2:
            waypoints = (waypoints[0], waypoints[0])
        self._robot.server.send_goal(
            BasePathGoal(
                waypoints_xy_m=waypoints,
                yaw_rad=yaw,
                lookahead_m=self.params.lookahead_m,
                max_speed_mps=self.params.max_speed_mps,
                tolerance_m=self.params.tolerance_m,
                tolerance_rad=self.params.tolerance_rad,
            )
        )
        self._driving = True
        return None

    def _where(self) -> str:
        if self.params.pose is None:
            return f"the place {self.params.place!r}"
        return f"the pose {self.params.pose}"

    def update(self) -> Status:
        """Watch the laser on the path ahead and the server's goal."""
        if self._no_path is not None:
            return self.fail(FailureReason.PATH_BLOCKED, self._no_path)
        server = self._robot.server
        if self._stopped_s is not None:
            # Stopped for a blocked path: wait until the base (and what it
            # carries) is still, then plan again with what the laser sees.
            hsr = self._robot.hsr
            still = float(np.linalg.norm(hsr.base_velocity()[:2])) < _STILL_MPS
            if not still or self.context.clock.now() - self._stopped_s < _PAUSE_S:
                self.feedback_message = "stopped: the path ahead is blocked"
                return Status.RUNNING
            self._stopped_s = None
            no_path = self._start_drive()
            if no_path is not None:
                return self.fail(FailureReason.PATH_BLOCKED, no_path)
            return Status.RUNNING
        if server.state is GoalState.ACTIVE:
            blocked = self._blocked() if self.params.laser else 0
            if blocked >= self.params.min_blocking_returns:
                server.cancel()
                self._driving = False
                if self._replans >= self.params.replans:
                    return self.fail(
                        FailureReason.PATH_BLOCKED,
                        f"the path to {self._where()} is blocked ({blocked} laser "
                        f"returns within {self.params.robot_radius_m} m of it) "
                        f"after {self._replans} replans",
                    )
                self._replans += 1
                self._stopped_s = self.context.clock.now()
                return Status.RUNNING
            assert self._plan is not None
            self.feedback_message = (
                f"driving to {self._where()} ({self._plan.length_m:.2f} m path, "
                f"{len(self._plan.waypoints_xy)} waypoints, {self._replans} replans)"
            )
            return Status.RUNNING
        self._driving = False
        result = server.result
        if result is None:
            return self.fail(
                FailureReason.CONTROLLER_ERROR, "the server is idle without a result"
            )
        if not result.succeeded:
            return self.fail(
                failure_reason(result.outcome),
                f"driving to {self._where()}: {result.message}",
            )
        self.feedback_message = f"at {self._where()}: {result.message}"
        return Status.SUCCESS

    def _blocked(self) -> int:
        """Laser returns on the path ahead that the map does not explain."""
        assert self._plan is not None
        hsr = self._robot.hsr
        points = hsr.laser_scan().points_world()
        if len(points) == 0:
            return 0
        pose = hsr.base_pose()
        ahead = _path_ahead(
            self._plan.waypoints_xy,
            np.array([pose.x_m, pose.y_m]),
            self.params.watch_ahead_m,
        )
        if len(ahead) < 2:
            return 0
        near = _distance_to_polyline(points[:, :2], ahead) < self.params.robot_radius_m
        if not near.any():
            return 0
        # Returns on mapped furniture are the map's (the goal's own table ahead):
        # within a cell's diagonal and the range noise of an occupied cell.
        known = self._map.grid.clearance_at(points[near, :2]) <= _KNOWN_WITHIN_M
        return int(np.count_nonzero(~known))

    def terminate(self, new_status: Status) -> None:
        """On preemption, cancel the drive and hold the robot."""
        if new_status is Status.INVALID and self._driving:
            self._robot.server.cancel()
            self._robot.hsr.hold()
        self._driving = False


def _path_ahead(
    waypoints: NDArray[np.float64], here: NDArray[np.float64], length_m: float
) -> NDArray[np.float64]:
    """The polyline from the point nearest ``here`` on it, ``length_m`` long."""
    best, best_d, best_t = 0, math.inf, 0.0
    for i in range(len(waypoints) - 1):
        a, b = waypoints[i], waypoints[i + 1]
        ab = b - a
        denom = float(ab @ ab)
        t = 0.0 if denom == 0.0 else float(np.clip((here - a) @ ab / denom, 0.0, 1.0))
        d = float(np.linalg.norm(a + t * ab - here))
        if d < best_d:
            best, best_d, best_t = i, d, t
    start = waypoints[best] + best_t * (waypoints[best + 1] - waypoints[best])
    out = [start]
    left = length_m
    prev = start
    for point in waypoints[best + 1 :]:
        step = float(np.linalg.norm(point - prev))
        if step >= left:
            out.append(prev + (point - prev) * (left / step))
            break
        out.append(point)
        left -= step
        prev = point
    return np.array(out)


def _distance_to_polyline(
    points: NDArray[np.float64], line: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Each point's distance to the polyline [m], (n,)."""
    best = np.full(len(points), np.inf)
    for a, b in itertools.pairwise(line):
        ab = b - a
        denom = float(ab @ ab)
        if denom == 0.0:
            d = np.linalg.norm(points - a, axis=1)
        else:
            t = np.clip((points - a) @ ab / denom, 0.0, 1.0)
            d = np.linalg.norm(points - (a + t[:, None] * ab), axis=1)
        best = np.minimum(best, d)
    return best
