r"""``FollowMotionExecutor``: the grasp point along a motion (goal (a) of the paper).

:meth:`~FollowMotionExecutor.start` refuses a goal the reach check cannot reach
(``unreachable``, before moving), then starts the motion in the base frame frozen
at the goal's start. Each control period :meth:`~FollowMotionExecutor.step`:

1. reads the joint states and odometry through the robot interface and computes
   the grasp point's pose and arm Jacobian (the Pinocchio model's chain of the
   grasp point, compiled: :mod:`world.robot.chain`);
2. steps the motion in the frozen frame and forms the desired velocity
   :math:`v = \dot y_{plan} + K_p (y_{plan} - y)` (feed-forward plus feedback),
   capped in speed;
3. splits it, eqs. (3)-(5): :math:`m_{cap}` from :math:`\sigma_{\min}` of the arm's
   position Jacobian, the arm takes :math:`m_{cap} v`, the base
   :math:`(1 - m_{cap}) v` in x-y (z stays with the arm; the base never rotates);
4. solves the arm's share with WDLS (:mod:`world.wholebody.ik`) on the 6-D task
   (position and the held grasp orientation, weighted), within joint speed and
   position limits;
5. judges: tracking error, success, timeout, and stalls at a joint limit or at the
   edge of the workspace (the server has already run the safety stop).

Steps 2-4 after the motion's step are one compiled call
(:mod:`world.wholebody._follow_kernel`); :mod:`world.wholebody.ik` holds the same
arithmetic in numpy, the reference the kernel is tested against.
"""

from __future__ import annotations

import numpy as np

from world.robot.names import ARM_JOINTS
from world.wholebody._vector import norm
from world.wholebody.context import ARM_IN_VECTOR, BASE_YAW_IN_VECTOR, ExecutorContext
from world.wholebody.executor import Finish, GoalExecutor
from world.wholebody.goals import FeedbackLog, FollowMotionGoal, MotionOutcome
from world.wholebody.stall import StallDetector

__all__ = ("FollowMotionExecutor",)

#: A joint within this of its limit counts as "at the limit" [m or rad].
_AT_LIMIT = 0.01


class FollowMotionExecutor(GoalExecutor[FollowMotionGoal]):
    """Follows a :class:`FollowMotionGoal` with the arm and, near singularity, the base.

    Args:
        context: the robot, its model and the control settings.
        goal: the motion, its goal and tolerances.
        feedback: the goal's feedback history, to append to.
    """

    def __init__(
        self,
        context: ExecutorContext,
        goal: FollowMotionGoal,
        feedback: FeedbackLog,
    ) -> None:
        super().__init__(context, goal, feedback)
        self._T_world_frame = np.eye(4)
        self._R_desired = np.eye(3)
        self._timeout_s = (
            goal.timeout_s
            if goal.timeout_s is not None
            else 2.0 * goal.duration_s + context.params.settle_time_s
        )
        self._stall = StallDetector(
            context.params.stall_window_s, context.params.stall_progress_m
        )
        p = context.params
        gains = np.array(
            [
                p.position_gain,
                p.max_hand_speed_mps,
                p.orientation_gain,
                p.max_rotation_speed_radps,
                p.sigma_low,
                p.sigma_high,
                p.period_s,
                p.joint_limit_margin,
            ]
        )
        # Imported here, not at the top: numba takes a while to import, and only
        # a process that follows motions needs it.
        from world.wholebody._follow_kernel import follow_packed, pack_constants

        self._kernel = follow_packed
        # What stays fixed over the goal, in one array (the kernel's views).
        scale, sx, sq_inv, self._lambda_max2, self._epsilon = (
            context.solver.kernel_arguments
        )
        self._constants = pack_constants(
            context.lower, context.upper, context.velocity_limit, gains, scale, sx,
            sq_inv,
        )  # fmt: skip

    def start(self, time_s: float) -> Finish | None:
        """Check the goal is reachable, then start the motion in the base frame.

        Args:
            time_s: sim time the goal starts [s].

        Returns:
            ``unreachable`` when the reach check misses the goal, else ``None``.
        """
        goal, context = self._goal, self._context
        self._t0 = time_s
        positions = context.positions()
        T_wg = context.grasp_point(positions)[0]
        self._R_desired = (
            T_wg[:3, :3].copy()
            if goal.orientation_world is None
            else np.asarray(goal.orientation_world)
        )
        reach = context.reach.check(
            positions,
            goal.goal_world,
            orientation_world=self._R_desired,
            use_base=goal.use_base,
            tolerance_m=goal.tolerance_m,
        )
        self._error = float(np.linalg.norm(goal.goal_world - T_wg[:3, 3]))
        if not reach.reachable:
            where = "with the base" if goal.use_base else "with the arm alone"
            return Finish(
                outcome=MotionOutcome.UNREACHABLE,
                message=f"goal {np.round(goal.goal_world, 3).tolist()} is not "
                f"reachable {where}: best IK solution misses it by "
                f"{reach.error_m:.3f} m",
                error_m=self._error,
            )
        pose = self._hsr.base_pose()
        self._T_world_frame = pose.T_world_base
        T_frame_world = np.linalg.inv(self._T_world_frame)
        start = T_frame_world[:3, :3] @ T_wg[:3, 3] + T_frame_world[:3, 3]
        target = T_frame_world[:3, :3] @ goal.goal_world + T_frame_world[:3, 3]
        goal.motion.begin(start, target, goal.duration_s)
        return None

    def step(self, time_s: float) -> Finish | None:
        """Step the motion, command arm and base, and judge the goal.

        Args:
            time_s: sim time [s].

        Returns:
            ``tracking_error``, ``succeeded``, ``timeout``, ``joint_limit`` or
            ``unreachable`` (stalled) when the goal is over, else ``None``.
        """
        goal, context = self._goal, self._context
        values = context.joint_vector()
        T_wg, jac = context.grasp_point_at(values)
        executed = T_wg[:3, 3]
        R_wf = self._T_world_frame[:3, :3]
        t_wf = self._T_world_frame[:3, 3]
        executed_frame = R_wf.T @ (executed - t_wf)
        planned_frame, velocity_frame = goal.motion.step(self._period, executed_frame)
        q_arm = values[ARM_IN_VECTOR]
        # Steps 2-4 compiled (world.wholebody._follow_kernel); the heading is the
        # odometry read at the top of this period (nothing has stepped since).
        qd, wanted, planned, v_base, sigma_min, m_cap = self._kernel(
            jac,
            executed,
            planned_frame,
            velocity_frame,
            self._T_world_frame,
            self._R_desired,
            T_wg[:3, :3],
            float(values[BASE_YAW_IN_VECTOR]),
            goal.use_base,
            q_arm,
            self._constants,
            self._lambda_max2,
            self._epsilon,
        )
        self._hsr.command_arm_velocities(qd)
        # The base never rotates; its share is a velocity in x-y.
        self._hsr.command_base_velocity(float(v_base[0]), float(v_base[1]), 0.0)
        self._feedback(
            planned, executed, m_cap=m_cap, sigma_min=sigma_min, phase=goal.motion.phase
        )

        self._error = error = norm(goal.goal_world - executed)
        lag = norm(planned - executed)
        elapsed = time_s - self._t0
        if lag > goal.tracking_limit_m:
            return Finish(
                outcome=MotionOutcome.TRACKING_ERROR,
                message=f"executed grasp point {lag:.3f} m from the plan "
                f"(limit {goal.tracking_limit_m:.3f} m)",
                error_m=error,
            )
        if goal.motion.finished and error < goal.tolerance_m:
            return Finish(
                outcome=MotionOutcome.SUCCEEDED,
                message=f"reached the goal within {error * 1000:.1f} mm",
                error_m=error,
            )
        if elapsed > self._timeout_s:
            return Finish(
                outcome=MotionOutcome.TIMEOUT,
                message=f"not at the goal after {elapsed:.1f} s (error {error:.3f} m)",
                error_m=error,
            )
        if not (goal.motion.finished and self._stall.stalled(time_s, error)):
            return None
        at_limit = [
            j
            for j, value, want in zip(ARM_JOINTS, q_arm, wanted, strict=True)
            if (value <= context.joint_limits[j][0] + _AT_LIMIT and want < 0.0)
            or (value >= context.joint_limits[j][1] - _AT_LIMIT and want > 0.0)
        ]
        if at_limit:
            return Finish(
                outcome=MotionOutcome.JOINT_LIMIT,
                message=f"stalled {error:.3f} m from the goal with "
                f"{', '.join(at_limit)} at its limit",
                error_m=error,
            )
        return Finish(
            outcome=MotionOutcome.UNREACHABLE,
            message=f"stalled {error:.3f} m from the goal "
            f"(sigma_min {sigma_min:.3f}, m_cap {m_cap:.2f})",
            error_m=error,
        )
