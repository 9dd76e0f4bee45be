r"""``WholeBodyServer``: the paper's whole-body framework as a non-blocking action.

The server is a :class:`world.sim.Controller`: the Sim calls :meth:`update` at the
control rate (100 Hz by default) between physics steps. A client sends one goal at
a time (:meth:`send_goal`), reads :attr:`feedback` while it runs and gets a
:attr:`result` with a typed outcome; :meth:`cancel` preempts. Nothing here blocks,
sleeps or steps the sim.

Following a motion (goal (a)), each control period:

1. reads the joint states and odometry through the robot interface (:class:`HSR`)
   and computes the grasp point's pose and arm Jacobian with Pinocchio;
2. steps the motion in the base frame frozen at the goal's start and forms the
   desired velocity :math:`v = \dot y_{plan} + K_p (y_{plan} - y)` (feed-forward
   plus feedback), capped in speed;
3. splits it, eqs. (3)-(5): :math:`m_{cap}` from :math:`\sigma_{\min}` of the arm's
   position Jacobian, the arm takes :math:`m_{cap} v`, the base
   :math:`(1 - m_{cap}) v` in x-y (z stays with the arm; the base never rotates);
4. solves the arm's share with WDLS (:mod:`world.wholebody.ik`) on the 6-D task
(position and
   the held grasp orientation, weighted), within joint speed and position limits;
5. checks for a safety stop (robot-environment contact force), tracking error,
   timeout, and stalls at a joint limit or at the edge of the workspace.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from world.errors import WorldError
from world.robot.kinematics import HSRKinematics
from world.robot.names import (
    ARM_JOINTS,
    BASE_JOINTS,
    GRASP_SITE,
    GRIPPER_JOINT,
    HEAD_JOINTS,
)
from world.rotations import rotation_error, rotation_z, wrap_angle
from world.wholebody.goals import (
    ArmConfigurationGoal,
    BasePoseGoal,
    FollowMotionGoal,
    Goal,
    GoalState,
    MotionFeedback,
    MotionOutcome,
    MotionResult,
)
from world.wholebody.ik import (
    DampingParams,
    WDLSSolver,
    capability,
    limit_joint_velocities,
    split_velocity,
)
from world.wholebody.linear_motion import min_jerk as _min_jerk
from world.wholebody.linear_motion import min_jerk_rate as _min_jerk_rate
from world.wholebody.params import WholeBodyParams
from world.wholebody.reach import ReachCheck

if TYPE_CHECKING:
    # Type-only: importing these at run time would close an import cycle
    # (world.sim and the robot's spec import world.robot and world.wholebody).
    from world.robot.hsr import HSR
    from world.sim import Sim


__all__ = ("WholeBodyServer",)

FloatArray = NDArray[np.float64]

#: A joint within this of its limit counts as "at the limit" [m or rad].
_AT_LIMIT = 0.01
#: Arm configuration goals stall when no joint moved this much over the window.
_CONFIG_STALL_RAD = 0.002
#: Joint-space tracking gain of configuration goals [1/s].
_CONFIG_GAIN = 5.0
#: Peak rate and peak acceleration of a minimum-jerk profile, per unit distance
#: and duration: 1.875 / T and 5.774 / T^2 (Flash & Hogan 1985).
_MIN_JERK_PEAK_RATE = 1.875
_MIN_JERK_PEAK_ACCEL = 5.7735


class WholeBodyServer:
    """Executes motions with the arm and, near singularity, the base.

    Args:
        sim: the Sim (the server registers itself as a controller).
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
        self._sim = sim
        self._hsr = hsr
        self.params = params or hsr.spec.wholebody
        self._kin = kinematics or HSRKinematics()
        self._limits = {j: hsr.joint_limits(j) for j in ARM_JOINTS}
        self._vmax = np.array([hsr.velocity_limit(j) for j in ARM_JOINTS])
        self._lower = np.array([self._limits[j][0] for j in ARM_JOINTS])
        self._upper = np.array([self._limits[j][1] for j in ARM_JOINTS])
        self._joint_weights = np.array(
            [self.params.joint_weights.get(j, 1.0) for j in ARM_JOINTS]
        )
        self._solver = WDLSSolver(
            6,
            len(ARM_JOINTS),
            task_weights=np.asarray(self.params.task_weights, dtype=np.float64),
            joint_weights=self._joint_weights,
            damping=DampingParams(
                lambda_max=self.params.damping_lambda_max,
                epsilon=self.params.damping_epsilon,
            ),
        )
        self._reach = ReachCheck(self._kin, self._limits)
        self._period = self.params.period_s
        self._state = GoalState.IDLE
        self._goal: Goal | None = None
        self._result: MotionResult | None = None
        self._feedback: list[MotionFeedback] = []
        self._reset_goal_state()
        sim.add_controller(self)
        sim.add_reset_hook(self._on_reset)

    # ------------------------------------------------------------ protocol
    @property
    def period_s(self) -> float:
        """Control period [s]."""
        return self._period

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
        return self._feedback[-1] if self._feedback else None

    @property
    def feedback_history(self) -> tuple[MotionFeedback, ...]:
        """Every feedback of the current (or last) goal."""
        return tuple(self._feedback)

    def grasp_point_world(self) -> FloatArray:
        """Where the grasp point is now, from the joint states (3,) [m]."""
        T_wg, _, _ = self._grasp_point()
        return T_wg[:3, 3].copy()

    def send_goal(self, goal: Goal) -> None:
        """Start a goal; a running goal is preempted first.

        Args:
            goal: a follow-motion, arm-configuration or base-pose goal.

        Raises:
            WorldError: a configuration goal names a joint the server cannot move.
        """
        if self._state is GoalState.ACTIVE:
            self.cancel()
        self._goal = goal
        self._result = None
        self._feedback = []
        self._reset_goal_state()
        self._state = GoalState.ACTIVE
        self._t0 = self._hsr.time_s
        pose = self._hsr.base_pose()
        self._last_base_xy = np.array([pose.x_m, pose.y_m])
        if isinstance(goal, FollowMotionGoal):
            self._start_follow(goal)
        elif isinstance(goal, ArmConfigurationGoal):
            self._start_configuration(goal)
        else:
            self._start_base(goal)

    def cancel(self) -> None:
        """Preempt the running goal: the robot stops and holds (no-op when idle)."""
        if self._state is not GoalState.ACTIVE:
            return
        self._finish(MotionOutcome.PREEMPTED, "cancelled by the client", self._error)

    def update(self, time_s: float) -> None:
        """One control period (called by the Sim).

        Args:
            time_s: sim time [s].
        """
        if self._state is not GoalState.ACTIVE or self._goal is None:
            return
        goal = self._goal
        self._accumulate_base_travel()
        force = self._hsr.environment_contact_force_N()
        if force > self.params.collision_force_N:
            self._finish(
                MotionOutcome.COLLISION,
                f"safety stop: robot-environment contact force {force:.1f} N > "
                f"{self.params.collision_force_N:.1f} N",
                self._error,
            )
            return
        if isinstance(goal, FollowMotionGoal):
            self._update_follow(goal, time_s)
        elif isinstance(goal, ArmConfigurationGoal):
            self._update_configuration(goal, time_s)
        else:
            self._update_base(goal, time_s)

    # ------------------------------------------------------------- helpers
    def _reset_goal_state(self) -> None:
        self._t0 = 0.0
        self._error = math.inf
        self._base_travel = 0.0
        self._last_base_xy = np.zeros(2)
        self._progress: list[tuple[float, float]] = []
        self._T_world_frame = np.eye(4)
        self._R_desired = np.eye(3)
        self._timeout_s = math.inf
        self._cfg_joints: tuple[str, ...] = ()
        self._cfg_start = np.zeros(0)
        self._cfg_delta = np.zeros(0)
        self._cfg_duration = 1.0

    def _on_reset(self) -> None:
        self._state = GoalState.IDLE
        self._goal = None
        self._result = None
        self._feedback = []
        self._reset_goal_state()

    def _positions(self) -> dict[str, float]:
        state = self._hsr.joint_state((*ARM_JOINTS, *HEAD_JOINTS, GRIPPER_JOINT))
        pose = self._hsr.base_pose()
        positions = dict(state.positions)
        positions.update(
            {
                BASE_JOINTS[0]: pose.x_m,
                BASE_JOINTS[1]: pose.y_m,
                BASE_JOINTS[2]: pose.yaw_rad,
            }
        )
        return positions

    def _accumulate_base_travel(self) -> None:
        pose = self._hsr.base_pose()
        xy = np.array([pose.x_m, pose.y_m])
        self._base_travel += _norm(xy - self._last_base_xy)
        self._last_base_xy = xy

    def _finish(self, outcome: MotionOutcome, message: str, error_m: float) -> None:
        self._hsr.hold()
        self._state = GoalState.DONE
        self._result = MotionResult(
            outcome=outcome,
            message=message,
            time_s=self._hsr.time_s,
            error_m=float(error_m),
            base_travel_m=self._base_travel,
            feedback=tuple(self._feedback),
        )

    def _stalled(self, time_s: float, error: float, threshold: float) -> bool:
        """Record progress; true when the error shrank less than ``threshold``."""
        self._progress.append((time_s, error))
        window = self.params.stall_window_s
        while self._progress and self._progress[0][0] < time_s - window - 1e-9:
            self._progress.pop(0)
        t_first, e_first = self._progress[0]
        return time_s - t_first >= window - 1e-9 and e_first - error < threshold

    def _feedback_now(
        self,
        planned: FloatArray,
        executed: FloatArray,
        *,
        m_cap: float = 1.0,
        sigma_min: float = math.nan,
        phase: float = 0.0,
    ) -> None:
        self._feedback.append(
            MotionFeedback(
                time_s=self._hsr.time_s,
                planned_world=planned.copy(),
                executed_world=executed.copy(),
                m_cap=m_cap,
                sigma_min=sigma_min,
                base_velocity=self._hsr.base_velocity_command(),
                phase=phase,
            )
        )

    def _grasp_point(self) -> tuple[FloatArray, FloatArray, dict[str, float]]:
        """Grasp-point pose, arm Jacobian (6, 5) and the joint positions, now."""
        positions = self._positions()
        q = self._kin.configuration(positions)
        T, jac = self._kin.pose_and_jacobian(GRASP_SITE, q, ARM_JOINTS)
        return T, jac, positions

    # ------------------------------------------------------- follow motion
    def _start_follow(self, goal: FollowMotionGoal) -> None:
        positions = self._positions()
        q = self._kin.configuration(positions)
        T_wg = self._kin.frame_pose(GRASP_SITE, q)
        self._R_desired = (
            T_wg[:3, :3].copy()
            if goal.orientation_world is None
            else np.asarray(goal.orientation_world)
        )
        reach = self._reach.check(
            positions,
            goal.goal_world,
            orientation_world=self._R_desired,
            use_base=goal.use_base,
            tolerance_m=goal.tolerance_m,
        )
        self._error = float(np.linalg.norm(goal.goal_world - T_wg[:3, 3]))
        if not reach.reachable:
            where = "with the base" if goal.use_base else "with the arm alone"
            self._finish(
                MotionOutcome.UNREACHABLE,
                f"goal {np.round(goal.goal_world, 3).tolist()} is not reachable "
                f"{where}: best IK solution misses it by {reach.error_m:.3f} m",
                self._error,
            )
            return
        pose = self._hsr.base_pose()
        self._T_world_frame = pose.T_world_base
        T_frame_world = np.linalg.inv(self._T_world_frame)
        start = T_frame_world[:3, :3] @ T_wg[:3, 3] + T_frame_world[:3, 3]
        target = T_frame_world[:3, :3] @ goal.goal_world + T_frame_world[:3, 3]
        goal.motion.begin(start, target, goal.duration_s)
        self._timeout_s = (
            goal.timeout_s
            if goal.timeout_s is not None
            else 2.0 * goal.duration_s + self.params.settle_time_s
        )

    def _update_follow(self, goal: FollowMotionGoal, time_s: float) -> None:
        p = self.params
        T_wg, jac, positions = self._grasp_point()
        executed = T_wg[:3, 3]
        R_wf = self._T_world_frame[:3, :3]
        t_wf = self._T_world_frame[:3, 3]
        executed_frame = R_wf.T @ (executed - t_wf)
        planned_frame, velocity_frame = goal.motion.step(self._period, executed_frame)
        planned = R_wf @ planned_frame + t_wf
        velocity = R_wf @ velocity_frame + p.position_gain * (planned - executed)
        speed = _norm(velocity)
        if speed > p.max_hand_speed_mps:
            velocity *= p.max_hand_speed_mps / speed
        omega = p.orientation_gain * rotation_error(self._R_desired, T_wg[:3, :3])
        omega_norm = _norm(omega)
        if omega_norm > p.max_rotation_speed_radps:
            omega *= p.max_rotation_speed_radps / omega_norm
        sigma_min = float(np.linalg.svd(jac[:3], compute_uv=False)[-1])
        m_cap = (
            capability(sigma_min, p.sigma_low, p.sigma_high) if goal.use_base else 1.0
        )
        v_arm, v_base = split_velocity(velocity, m_cap)
        solution = self._solver.solve(jac, np.concatenate([v_arm, omega]))
        q_arm = np.array([positions[j] for j in ARM_JOINTS])
        qd = limit_joint_velocities(
            solution.qd,
            q_arm,
            lower=self._lower,
            upper=self._upper,
            velocity_limit=self._vmax,
            dt_s=self._period,
            margin=p.joint_limit_margin,
        )
        self._hsr.command_joint_velocities(
            dict(zip(ARM_JOINTS, qd.tolist(), strict=True))
        )
        # The base never rotates; its share is a world-frame velocity in x-y.
        yaw = self._hsr.base_pose().yaw_rad
        v_base_frame = rotation_z(yaw).T @ v_base
        self._hsr.command_base_velocity(
            float(v_base_frame[0]), float(v_base_frame[1]), 0.0
        )
        self._feedback_now(
            planned, executed, m_cap=m_cap, sigma_min=sigma_min, phase=goal.motion.phase
        )

        self._error = _norm(goal.goal_world - executed)
        lag = _norm(planned - executed)
        elapsed = time_s - self._t0
        if lag > goal.tracking_limit_m:
            self._finish(
                MotionOutcome.TRACKING_ERROR,
                f"executed grasp point {lag:.3f} m from the plan "
                f"(limit {goal.tracking_limit_m:.3f} m)",
                self._error,
            )
        elif goal.motion.finished and self._error < goal.tolerance_m:
            self._finish(
                MotionOutcome.SUCCEEDED,
                f"reached the goal within {self._error * 1000:.1f} mm",
                self._error,
            )
        elif elapsed > self._timeout_s:
            self._finish(
                MotionOutcome.TIMEOUT,
                f"not at the goal after {elapsed:.1f} s (error {self._error:.3f} m)",
                self._error,
            )
        elif goal.motion.finished and self._stalled(
            time_s, self._error, p.stall_progress_m
        ):
            at_limit = [
                j
                for j, value, want in zip(ARM_JOINTS, q_arm, solution.qd, strict=True)
                if (value <= self._limits[j][0] + _AT_LIMIT and want < 0.0)
                or (value >= self._limits[j][1] - _AT_LIMIT and want > 0.0)
            ]
            if at_limit:
                self._finish(
                    MotionOutcome.JOINT_LIMIT,
                    f"stalled {self._error:.3f} m from the goal with "
                    f"{', '.join(at_limit)} at its limit",
                    self._error,
                )
            else:
                self._finish(
                    MotionOutcome.UNREACHABLE,
                    f"stalled {self._error:.3f} m from the goal "
                    f"(sigma_min {sigma_min:.3f}, m_cap {m_cap:.2f})",
                    self._error,
                )

    # ------------------------------------------------- arm configurations
    def _start_configuration(self, goal: ArmConfigurationGoal) -> None:
        movable = (*ARM_JOINTS, *HEAD_JOINTS)
        unknown = [j for j in goal.positions if j not in movable]
        if unknown:
            raise WorldError(
                f"configuration {goal.name!r} names joints the server cannot move: "
                f"{unknown}; valid choices: {', '.join(movable)}"
            )
        outside = [
            j
            for j, v in goal.positions.items()
            if not _within(v, self._hsr.joint_limits(j))
        ]
        if outside:
            self._finish(
                MotionOutcome.JOINT_LIMIT,
                f"configuration {goal.name!r} puts {', '.join(outside)} outside "
                "their limits",
                math.inf,
            )
            return
        self._timeout_s = goal.timeout_s
        # Like a joint trajectory controller: every joint follows one minimum-jerk
        # profile of a common duration, so all arrive together (no joint sweeps the
        # hand through the table while a slower one is still on its way).
        joints = tuple(goal.positions)
        start = self._hsr.joint_state(joints).positions
        self._cfg_joints = joints
        self._cfg_start = np.array([start[j] for j in joints])
        self._cfg_delta = (
            np.array([goal.positions[j] for j in joints]) - self._cfg_start
        )
        vmax = np.array([self._hsr.velocity_limit(j) for j in joints])
        amax = np.array([self._hsr.spec.servos[j].max_acceleration for j in joints])
        span = np.abs(self._cfg_delta)
        self._cfg_duration = max(
            self._period,
            float(np.max(_MIN_JERK_PEAK_RATE * span / vmax, initial=0.0)),
            float(np.max(np.sqrt(_MIN_JERK_PEAK_ACCEL * span / amax), initial=0.0)),
        )

    def _update_configuration(self, goal: ArmConfigurationGoal, time_s: float) -> None:
        joints = self._cfg_joints
        state = self._hsr.joint_state(joints)
        elapsed = time_s - self._t0
        s = min(1.0, (elapsed + self._period) / self._cfg_duration)
        blend, rate = _min_jerk(s), _min_jerk_rate(s) / self._cfg_duration
        planned = self._cfg_start + self._cfg_delta * blend
        current = np.array([state.positions[j] for j in joints])
        if s < 1.0:
            command = self._cfg_delta * rate + _CONFIG_GAIN * (planned - current)
            self._hsr.command_joint_velocities(
                dict(zip(joints, command.tolist(), strict=True))
            )
        else:
            self._hsr.command_joint_positions(dict(goal.positions))
        errors = {j: abs(state.positions[j] - v) for j, v in goal.positions.items()}
        self._error = max(errors.values()) if errors else 0.0
        T_wg, _, _ = self._grasp_point()
        self._feedback_now(T_wg[:3, 3], T_wg[:3, 3])
        if self._error < goal.tolerance:
            self._finish(
                MotionOutcome.SUCCEEDED,
                f"reached {goal.name!r} (largest joint error {self._error:.4f})",
                self._error,
            )
        elif elapsed > self._timeout_s:
            worst = max(errors, key=lambda j: errors[j])
            self._finish(
                MotionOutcome.TIMEOUT,
                f"{goal.name!r} not reached after {elapsed:.1f} s ({worst} off by "
                f"{errors[worst]:.3f})",
                self._error,
            )
        elif s >= 1.0 and self._stalled(time_s, self._error, _CONFIG_STALL_RAD):
            # Every target is within its limits (checked at the start), so a joint
            # that stops short is blocked: a collision sensed as following error,
            # the way the real robot's servos detect one.
            worst = max(errors, key=lambda j: errors[j])
            self._finish(
                MotionOutcome.COLLISION,
                f"{goal.name!r}: {worst} blocked {errors[worst]:.3f} from its target "
                "(following error)",
                self._error,
            )

    # ---------------------------------------------------------- base pose
    def _start_base(self, goal: BasePoseGoal) -> None:
        self._timeout_s = goal.timeout_s

    def _update_base(self, goal: BasePoseGoal, time_s: float) -> None:
        p = self.params
        limits = self._hsr.spec.base
        pose = self._hsr.base_pose()
        delta = np.array([goal.x_m - pose.x_m, goal.y_m - pose.y_m])
        distance = _norm(delta)
        yaw_error = wrap_angle(goal.yaw_rad - pose.yaw_rad)
        # Fastest speed that can still stop at the goal within the acceleration.
        speed = min(
            limits.max_linear_speed_mps,
            p.base_position_gain * distance,
            math.sqrt(2.0 * limits.max_linear_acceleration_mps2 * distance),
        )
        v_world = delta / distance * speed if distance > 1e-9 else np.zeros(2)
        wz = math.copysign(
            min(
                limits.max_angular_speed_radps,
                p.base_yaw_gain * abs(yaw_error),
                math.sqrt(
                    2.0 * limits.max_angular_acceleration_radps2 * abs(yaw_error)
                ),
            ),
            yaw_error,
        )
        v_base = rotation_z(pose.yaw_rad)[:2, :2].T @ v_world
        self._hsr.command_base_velocity(float(v_base[0]), float(v_base[1]), wz)
        target = np.array([goal.x_m, goal.y_m, 0.0])
        here = np.array([pose.x_m, pose.y_m, 0.0])
        self._feedback_now(target, here)
        self._error = distance
        moving = _norm(self._hsr.base_velocity()[:2])
        elapsed = time_s - self._t0
        if (
            distance < goal.tolerance_m
            and abs(yaw_error) < goal.tolerance_rad
            and moving < p.base_settle_speed_mps
        ):
            self._finish(
                MotionOutcome.SUCCEEDED,
                f"base within {distance * 1000:.1f} mm and "
                f"{math.degrees(abs(yaw_error)):.2f} deg of the goal",
                distance,
            )
        elif elapsed > self._timeout_s:
            self._finish(
                MotionOutcome.TIMEOUT,
                f"base {distance:.3f} m / {math.degrees(abs(yaw_error)):.1f} deg from "
                f"the goal after {elapsed:.1f} s",
                distance,
            )


def _within(value: float, limits: tuple[float, float]) -> bool:
    return limits[0] - 1e-9 <= value <= limits[1] + 1e-9


def _norm(vector: FloatArray) -> float:
    # np.linalg.norm costs several microseconds of overhead per call on these
    # 2- and 3-vectors; the control loop calls it a handful of times per period.
    return math.sqrt(float(vector @ vector))
