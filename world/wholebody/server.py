"""``WholeBodyServer``: the paper's whole-body framework as a non-blocking action.

The server is a :class:`world.sim.Controller`: the Sim calls :meth:`update` at the
control rate (100 Hz by default) between physics steps. A client sends one goal at
a time (:meth:`send_goal`), reads :attr:`feedback` while it runs and gets a
:attr:`result` with a typed outcome; :meth:`cancel` preempts. Nothing here blocks,
sleeps or steps the sim.

The server keeps only the goal lifecycle: it picks the goal's executor by the
goal's type (:data:`EXECUTORS`), runs the safety stop (robot-environment contact
force) every control period before the executor's step, ends the goal when the
executor returns a :class:`~world.wholebody.executor.Finish` or the client cancels
(holds the robot, builds the :class:`MotionResult`) and counts the base's travel.
What each goal kind does is its executor's (:mod:`world.wholebody.follow`,
:mod:`world.wholebody.configuration`, :mod:`world.wholebody.base_pose`). A new goal
kind is a goal dataclass in :mod:`world.wholebody.goals`, an executor module, and
one line in :data:`EXECUTORS`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from world.errors import WorldError
from world.robot.kinematics import HSRKinematics
from world.robot.names import ARM_JOINTS
from world.robot.travel import BaseTravel
from world.wholebody.base_path import BasePathExecutor
from world.wholebody.base_pose import BasePoseExecutor
from world.wholebody.configuration import ArmConfigurationExecutor
from world.wholebody.context import ExecutorContext
from world.wholebody.executor import Finish, GoalExecutor
from world.wholebody.follow import FollowMotionExecutor
from world.wholebody.goals import (
    ArmConfigurationGoal,
    BasePathGoal,
    BasePoseGoal,
    FeedbackLog,
    FollowMotionGoal,
    Goal,
    GoalState,
    MotionFeedback,
    MotionOutcome,
    MotionResult,
)
from world.wholebody.params import WholeBodyParams
from world.wholebody.preview import MotionPreview, preview_follow
from world.wholebody.reach import ReachCheck
from world.wholebody.safety import EaseOff, PoseHistory, SafetyMonitor

if TYPE_CHECKING:
    # Type-only: importing these at run time would close an import cycle
    # (world.sim and the robot's spec import world.robot and world.wholebody).
    from world.robot.hsr import HSR
    from world.sim import Sim


__all__ = ("EXECUTORS", "ExecutorFactory", "WholeBodyServer")

FloatArray = NDArray[np.float64]

#: Where the odometry's x sits in a :meth:`PoseHistory.read` (the arm's joints
#: first, then x, y, yaw).
_BASE_X = len(ARM_JOINTS)

#: Builds the executor of one goal from the shared context, the goal and the
#: goal's feedback history (an executor class is one).
ExecutorFactory = Callable[[ExecutorContext, Any, FeedbackLog], GoalExecutor[Any]]

#: The executor of each goal type.
EXECUTORS: Mapping[type, ExecutorFactory] = MappingProxyType(
    {
        FollowMotionGoal: FollowMotionExecutor,
        ArmConfigurationGoal: ArmConfigurationExecutor,
        BasePoseGoal: BasePoseExecutor,
        BasePathGoal: BasePathExecutor,
    }
)


class WholeBodyServer:
    """Executes motions with the arm and, near singularity, the base.

    Args:
        sim: the Sim (the server registers itself as a controller and a reset
            hook; it keeps no reference to it).
        hsr: the robot interface; the only way the server senses and acts.
        params: control parameters (default: the robot file's ``wholebody``).
        kinematics: the robot's Pinocchio model (default: built from hsrb.xml).

    Raises:
        WorldError: the control period is not a whole number of physics steps.
    """

    def __init__(
        self,
        sim: Sim,
        hsr: HSR,
        params: WholeBodyParams | None = None,
        kinematics: HSRKinematics | None = None,
    ) -> None:
        self._hsr = hsr
        self._context = ExecutorContext.for_robot(
            hsr, params or hsr.spec.wholebody, kinematics or HSRKinematics()
        )
        self._state = GoalState.IDLE
        self._goal: Goal | None = None
        self._executor: GoalExecutor[Any] | None = None
        self._result: MotionResult | None = None
        self._feedback = FeedbackLog()
        self._travel = BaseTravel()
        safety = self._context.params.safety
        self._history = PoseHistory(
            hsr, round(safety.ease_back_s / self._context.params.period_s)
        )
        self._monitor: SafetyMonitor | None = None
        self._easing: EaseOff | None = None
        sim.add_controller(self)
        sim.add_reset_hook(self._on_reset)

    # ------------------------------------------------------------ protocol
    @property
    def period_s(self) -> float:
        """Control period [s]."""
        return self._context.params.period_s

    @property
    def params(self) -> WholeBodyParams:
        """Control parameters."""
        return self._context.params

    @property
    def kinematics(self) -> HSRKinematics:
        """The robot's Pinocchio model the server controls with."""
        return self._context.kinematics

    @property
    def reach_check(self) -> ReachCheck:
        """The reach check that refuses follow-motion goals before they start."""
        return self._context.reach

    def preview(
        self, goal: FollowMotionGoal, positions: Mapping[str, float]
    ) -> MotionPreview:
        """What this server would do with ``goal`` from ``positions``, on the model.

        The follow executor with the server's own model, parameters and solver,
        driving a :class:`~world.wholebody.preview.KinematicRobot` (no physics);
        nothing moves (:func:`~world.wholebody.preview.preview_follow`).
        """
        return preview_follow(goal, positions, context=self._context)

    @property
    def state(self) -> GoalState:
        """Idle, active or done."""
        return self._state

    @property
    def goal(self) -> Goal | None:
        """The current (or last) goal."""
        return self._goal

    @property
    def result(self) -> MotionResult | None:
        """The last goal's result, once it is done."""
        return self._result

    @property
    def feedback(self) -> MotionFeedback | None:
        """The latest feedback of the current goal."""
        return self._feedback.last()

    @property
    def feedback_history(self) -> tuple[MotionFeedback, ...]:
        """Every feedback of the current (or last) goal."""
        return self._feedback.entries()

    def positions(self) -> dict[str, float]:
        """The joint positions now, as the server's kinematics reads them.

        Returns:
            Position by joint name [m or rad]: arm, head, gripper and the base's
            odometry (``odom_x``, ``odom_y``, ``odom_t``).
        """
        return self._context.positions()

    def grasp_point_world(self) -> FloatArray:
        """Where the grasp point is now, from the joint states (3,) [m]."""
        return self._context.grasp_point_pose()[:3, 3].copy()

    def send_goal(self, goal: Goal) -> None:
        """Start a goal; a running goal is preempted first.

        Args:
            goal: a follow-motion, arm-configuration or base-pose goal (a type in
                :data:`EXECUTORS`).

        Raises:
            WorldError: the goal's type has no executor, or a configuration goal
                names a joint the server cannot move; a running goal keeps
                running.
        """
        factory = EXECUTORS.get(type(goal))
        if factory is None:
            raise WorldError(
                f"the whole-body server has no executor for {type(goal).__name__}; "
                f"valid goals: {', '.join(t.__name__ for t in EXECUTORS)} (add the "
                "goal's executor to world.wholebody.server.EXECUTORS)"
            )
        feedback = FeedbackLog()
        executor = factory(self._context, goal, feedback)
        if self._state is GoalState.ACTIVE:
            self.cancel()
        self._goal = goal
        self._executor = executor
        self._result = None
        self._feedback = feedback
        self._state = GoalState.ACTIVE
        self._easing = None
        self._travel.reset(self._hsr.base_pose())
        safety = self._context.params.safety
        limits = (
            safety.configuration
            if isinstance(goal, ArmConfigurationGoal)
            else safety.moving
        )
        self._monitor = SafetyMonitor(self._hsr, limits, self._context.kinematics)
        self._history.clear()
        self._history.record()
        finish = executor.start(self._hsr.time_s)
        if finish is not None:
            self._finish(finish)

    def cancel(self) -> None:
        """Preempt the running goal: the robot stops and holds (no-op when idle)."""
        if self._state is not GoalState.ACTIVE or self._executor is None:
            return
        self._finish(
            Finish(
                outcome=MotionOutcome.PREEMPTED,
                message="cancelled by the client",
                error_m=self._executor.error_m,
            )
        )

    def update(self, time_s: float) -> None:
        """One control period (called by the Sim).

        Args:
            time_s: sim time [s].
        """
        if self._easing is not None and self._easing.step(time_s):
            self._easing = None
        if self._state is not GoalState.ACTIVE or self._executor is None:
            return
        # One gather for the travel counter and the pose history (nothing steps
        # between their reads).
        pose = self._history.read()
        self._travel.update_xy(float(pose[_BASE_X]), float(pose[_BASE_X + 1]))
        assert self._monitor is not None  # set with the executor
        goal = self._goal
        guard = goal.stop_at_contact_N if isinstance(goal, FollowMotionGoal) else None
        touch: float | None = None
        if guard is not None and (touch := self._monitor.wrist_change_N()) > guard:
            self._finish(
                Finish(
                    outcome=MotionOutcome.SUCCEEDED,
                    message=f"contact: wrist force changed by {touch:.1f} N",
                    error_m=self._executor.error_m,
                )
            )
            return
        reason = self._monitor.check(touch)  # the guard's reading, if it took one
        if reason is not None:
            self._finish(
                Finish(
                    outcome=MotionOutcome.COLLISION,
                    message=f"safety stop: {reason}",
                    error_m=self._executor.error_m,
                )
            )
            return
        self._history.append(pose)
        finish = self._executor.step(time_s)
        if finish is not None:
            self._finish(finish)

    # ------------------------------------------------------------- helpers
    def _on_reset(self) -> None:
        self._easing = None
        self._monitor = None
        self._history.clear()
        self._state = GoalState.IDLE
        self._goal = None
        self._executor = None
        self._result = None
        self._feedback = FeedbackLog()
        self._travel = BaseTravel()

    def _finish(self, finish: Finish) -> None:
        """End the goal: hold the robot (ease off after a safety stop), record it."""
        self._hsr.hold()
        back_to = self._history.oldest()
        if finish.outcome is MotionOutcome.COLLISION and back_to is not None:
            safety = self._context.params.safety
            self._easing = EaseOff(
                self._hsr,
                back_to,
                until_s=self._hsr.time_s + safety.ease_max_s,
                speed_mps=safety.ease_speed_mps,
            )
        self._state = GoalState.DONE
        self._executor = None
        self._result = MotionResult(
            outcome=finish.outcome,
            message=finish.message,
            time_s=self._hsr.time_s,
            error_m=float(finish.error_m),
            base_travel_m=self._travel.distance_m,
            log=self._feedback,
        )
