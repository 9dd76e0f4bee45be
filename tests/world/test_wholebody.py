"""The whole-body action server on the simulated HSR (issue 5's "must show")."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest

from primitives import DMPStepper
from world import HSR, Sim
from world.wholebody.goals import (
    ArmConfigurationGoal,
    BasePoseGoal,
    FollowMotionGoal,
    Goal,
    GoalState,
    MotionOutcome,
    MotionResult,
)
from world.wholebody.linear_motion import LinearMotion
from world.wholebody.server import WholeBodyServer

GOAL_TOL_M = 0.01  # the 1 cm
BASE_STILL_M = 0.01  # "base travel under 1 cm" for arm-reachable goals
STOP_WITHIN_S = 0.2  # a cancelled goal stops the robot within 0.2 s of sim time
STOPPED_MPS = 0.005  # below this the base counts as stopped [m/s]
STOPPED_RADPS = 0.01  # below this a joint counts as stopped [rad/s or m/s]
# Hand above the dining table (top 0.74 m) with the wrist clear of it.
SAFE_Z_M = 0.90
#: Pregrasp for these tests: grasp point 0.36 m ahead of the base at 0.86 m, palm
#: forward (found with the server's reach check; see docs/wholebody.md).
PREGRASP = {
    "arm_lift_joint": 0.186,
    "arm_flex_joint": -0.025,
    "arm_roll_joint": 0.0,
    "wrist_flex_joint": -1.545,
    "wrist_roll_joint": 0.0,
}
ARM = tuple(PREGRASP)


@pytest.fixture(scope="module")
def rig() -> Iterator[tuple[Sim, HSR, WholeBodyServer]]:
    sim = Sim.load("dining_table", "noodle_box")
    hsr = HSR(sim)
    server = WholeBodyServer(sim, hsr)
    yield sim, hsr, server
    sim.close()


def _run(
    sim: Sim, server: WholeBodyServer, goal: Goal, budget_s: float = 60.0
) -> MotionResult:
    server.send_goal(goal)
    t_end = sim.time_s + budget_s
    while server.state is GoalState.ACTIVE:
        assert sim.time_s < t_end, "the server never finished the goal"
        sim.advance(0.05)
    assert server.result is not None
    return server.result


@pytest.fixture
def at_pregrasp(
    rig: tuple[Sim, HSR, WholeBodyServer],
) -> tuple[Sim, HSR, WholeBodyServer]:
    sim, _hsr, server = rig
    sim.reset(0)
    result = _run(
        sim, server, ArmConfigurationGoal(positions=PREGRASP, name="pregrasp")
    )
    assert result.outcome is MotionOutcome.SUCCEEDED, result.message
    return rig


def _grasp_point(server: WholeBodyServer) -> np.ndarray:
    assert server.feedback is not None
    return server.feedback.executed_world


def test_arm_reachable_goal_without_base(at_pregrasp) -> None:
    sim, _hsr, server = at_pregrasp
    goal = np.array([0.55, 0.078, 0.80])
    result = _run(
        sim,
        server,
        FollowMotionGoal(motion=LinearMotion(), goal_world=goal, duration_s=4.0),
    )
    assert result.outcome is MotionOutcome.SUCCEEDED, result.message
    assert np.linalg.norm(_grasp_point(server) - goal) < GOAL_TOL_M
    assert result.error_m < GOAL_TOL_M
    assert result.base_travel_m < BASE_STILL_M
    assert all(f.m_cap == 1.0 for f in result.feedback)


def _arm_reach(server: WholeBodyServer, z: float) -> float:
    """Farthest distance ahead of the base the arm alone brings the grasp point."""
    reachable = 0.0
    for ahead in np.arange(0.40, 1.00, 0.01):
        result = server.reach_check.check(  # the server's own check, arm only
            server.positions(),
            np.array([-ahead, -0.078, z]),  # the robot faces -x, away from the table
            orientation_world=None,
            use_base=False,
            tolerance_m=GOAL_TOL_M,
        )
        if not result.reachable:
            break
        reachable = ahead
    return float(reachable)


def test_goal_beyond_reach_moves_base_only_near_singularity(rig) -> None:
    sim, hsr, server = rig
    sim.reset(0)
    # Turn away from the table so 0.3 m beyond reach is free space.
    turned = _run(sim, server, BasePoseGoal(x_m=0.0, y_m=0.0, yaw_rad=np.pi))
    assert turned.outcome is MotionOutcome.SUCCEEDED, turned.message
    ready = _run(sim, server, ArmConfigurationGoal(positions=PREGRASP, name="pregrasp"))
    assert ready.outcome is MotionOutcome.SUCCEEDED, ready.message
    yaw_before = hsr.base_pose().yaw_rad
    reach = _arm_reach(server, SAFE_Z_M)
    assert 0.55 < reach < 0.8
    goal = np.array([-(reach + 0.3), -0.078, SAFE_Z_M])
    result = _run(
        sim,
        server,
        FollowMotionGoal(motion=LinearMotion(), goal_world=goal, duration_s=10.0),
    )
    assert result.outcome is MotionOutcome.SUCCEEDED, result.message
    assert np.linalg.norm(_grasp_point(server) - goal) < GOAL_TOL_M
    assert result.base_travel_m > 0.2
    sigma_high = server.params.sigma_high
    moving = [f for f in result.feedback if np.linalg.norm(f.base_velocity[:2]) > 1e-9]
    assert moving, "the base never moved"
    assert all(f.sigma_min < sigma_high for f in moving)
    assert all(0.0 <= f.m_cap <= 1.0 for f in result.feedback)
    assert min(f.m_cap for f in result.feedback) < 0.5
    assert abs(hsr.base_pose().yaw_rad - yaw_before) < 1e-3  # it never rotated


def test_path_through_the_table_is_a_collision(at_pregrasp) -> None:
    sim, _hsr, server = at_pregrasp
    goal = np.array([0.55, 0.078, 0.70])  # 10 cm into the table, below its top
    result = _run(
        sim,
        server,
        FollowMotionGoal(motion=LinearMotion(), goal_world=goal, duration_s=4.0),
    )
    assert result.outcome is MotionOutcome.COLLISION, result.message
    # Stopped by what the robot senses (here the hand on the table top, felt by
    # the wrist sensor), not by the simulator's contact forces.
    assert result.message.startswith("safety stop: wrist force changed by")


def test_a_guarded_move_ends_where_the_hand_touches_down(at_pregrasp) -> None:
    # The same move into the table, guarded: it succeeds where the wrist first
    # feels the table, before the safety stop's limit, and the hand stays there.
    sim, hsr, server = at_pregrasp
    goal = np.array([0.55, 0.078, 0.70])
    guard = 0.5 * server.params.safety.moving.wrist_force_N
    before = hsr.wrist_wrench().force_N.copy()
    result = _run(
        sim,
        server,
        FollowMotionGoal(
            motion=LinearMotion(),
            goal_world=goal,
            duration_s=4.0,
            stop_at_contact_N=guard,
        ),
    )
    assert result.outcome is MotionOutcome.SUCCEEDED, result.message
    assert result.message.startswith("contact: wrist force changed by")
    touched = float(result.message.split()[-2])
    assert guard < touched < server.params.safety.moving.wrist_force_N
    stopped_at = _grasp_point(server)
    assert stopped_at[2] > goal[2] + 0.05  # well short of the goal in the table
    sim.advance(0.5)
    felt = float(np.linalg.norm(hsr.wrist_wrench().force_N - before))
    assert felt < server.params.safety.moving.wrist_force_N  # holding, not pushing


def test_a_guard_must_be_positive() -> None:
    with pytest.raises(ValueError, match="stop_at_contact_N"):
        FollowMotionGoal(
            motion=LinearMotion(),
            goal_world=np.zeros(3),
            duration_s=1.0,
            stop_at_contact_N=0.0,
        )


@pytest.mark.parametrize(
    "goal", [(0.5, 0.078, 2.0), (0.6, 0.078, -0.3)], ids=["too-high", "below-the-floor"]
)
def test_impossible_goal_ends_with_a_reason(at_pregrasp, goal) -> None:
    sim, _hsr, server = at_pregrasp
    start = sim.time_s
    result = _run(
        sim,
        server,
        FollowMotionGoal(
            motion=LinearMotion(), goal_world=np.array(goal), duration_s=4.0
        ),
        budget_s=30.0,
    )
    assert result.outcome is MotionOutcome.UNREACHABLE, result.message
    assert sim.time_s - start < 1.0  # refused before moving, not after a timeout


def test_lagging_robot_is_a_tracking_error(at_pregrasp) -> None:
    sim, _hsr, server = at_pregrasp
    # 0.4 m in 1 s asks for 0.75 m/s at the peak; the hand is capped far lower.
    goal = np.array([0.6, 0.078, SAFE_Z_M + 0.2])
    result = _run(
        sim,
        server,
        FollowMotionGoal(motion=LinearMotion(), goal_world=goal, duration_s=1.0),
    )
    assert result.outcome is MotionOutcome.TRACKING_ERROR, result.message


def test_configuration_outside_limits_is_refused(rig) -> None:
    sim, _hsr, server = rig
    sim.reset(0)
    result = _run(
        sim,
        server,
        ArmConfigurationGoal(positions={"arm_lift_joint": 0.9}, name="too-high"),
    )
    assert result.outcome is MotionOutcome.JOINT_LIMIT


def test_configuration_joints_arrive_together(rig) -> None:
    sim, hsr, server = rig
    sim.reset(0)
    result = _run(
        sim, server, ArmConfigurationGoal(positions=PREGRASP, name="pregrasp")
    )
    assert result.outcome is MotionOutcome.SUCCEEDED
    state = hsr.joint_state(ARM).positions
    assert all(abs(state[j] - PREGRASP[j]) < 0.01 for j in ARM)


def test_base_pose_goal(rig) -> None:
    sim, hsr, server = rig
    sim.reset(0)
    result = _run(sim, server, BasePoseGoal(x_m=-0.2, y_m=0.15, yaw_rad=0.3))
    assert result.outcome is MotionOutcome.SUCCEEDED, result.message
    pose = hsr.base_pose()
    assert np.hypot(pose.x_m + 0.2, pose.y_m - 0.15) < 0.01
    assert abs(pose.yaw_rad - 0.3) < 0.02
    assert result.base_travel_m == pytest.approx(np.hypot(0.2, 0.15), abs=0.02)


def test_short_timeout_ends_the_goal(rig) -> None:
    sim, _hsr, server = rig
    sim.reset(0)
    result = _run(
        sim, server, BasePoseGoal(x_m=-1.0, y_m=0.0, yaw_rad=0.0, timeout_s=0.5)
    )
    assert result.outcome is MotionOutcome.TIMEOUT


def test_feedback_has_plan_and_execution(at_pregrasp) -> None:
    sim, _hsr, server = at_pregrasp
    goal = np.array([0.50, 0.078, 0.85])
    result = _run(
        sim,
        server,
        FollowMotionGoal(motion=LinearMotion(), goal_world=goal, duration_s=3.0),
    )
    assert result.outcome is MotionOutcome.SUCCEEDED
    times = [f.time_s for f in result.feedback]
    assert times == sorted(times)
    assert len(times) >= 3.0 / server.period_s
    phases = [f.phase for f in result.feedback]
    assert phases[0] > 0.9 and phases[-1] == pytest.approx(0.0, abs=1e-9)
    planned = np.array([f.planned_world for f in result.feedback])
    executed = np.array([f.executed_world for f in result.feedback])
    # Fig. 6 of the paper: planned and executed differ, but within tolerance.
    assert np.max(np.linalg.norm(planned - executed, axis=1)) < 0.03


def test_follows_a_learned_primitive(at_pregrasp) -> None:
    # world never imports primitives; the test joins them as the skills do.
    from primitives import PrimitiveContext, PrimitiveLibrary

    sim, _hsr, server = at_pregrasp
    choice = PrimitiveLibrary.load().select(
        "grasp", PrimitiveContext(surface_height_m=0.74)
    )
    stepper = DMPStepper(choice.dmp.subset(("x", "y", "z")))
    goal = np.array([0.55, 0.078, 0.80])
    result = _run(
        sim, server, FollowMotionGoal(motion=stepper, goal_world=goal, duration_s=5.0)
    )
    assert result.outcome is MotionOutcome.SUCCEEDED, result.message
    assert np.linalg.norm(_grasp_point(server) - goal) < GOAL_TOL_M
    planned = np.array([f.planned_world for f in result.feedback])
    executed = np.array([f.executed_world for f in result.feedback])
    assert np.max(np.linalg.norm(planned - executed, axis=1)) < 0.03
    # The primitive's shape, not a straight line: the path leaves the chord.
    chord = goal - planned[0]
    offsets = np.cross(planned - planned[0], chord / np.linalg.norm(chord))
    assert np.max(np.linalg.norm(offsets, axis=1)) > 0.01


def test_jacobian_matches_finite_differences(rig) -> None:
    _sim, _hsr, server = rig
    kin = server.kinematics
    rng = np.random.default_rng(7)
    joints = ("odom_x", "odom_y", "odom_t", *ARM, "head_pan_joint", "head_tilt_joint")
    FD_STEP = 1e-6
    FD_TOL = 1e-5  # central differences: O(h^2) truncation plus rounding
    for _ in range(5):
        positions = {j: float(rng.uniform(-0.5, 0.0)) for j in joints}
        positions["arm_lift_joint"] = float(rng.uniform(0.0, 0.6))
        for frame in ("grasp_point", "head_rgbd_sensor"):
            jac = kin.frame_jacobian(frame, kin.configuration(positions), joints)
            for k, joint in enumerate(joints):
                plus = kin.frame_pose(
                    frame,
                    kin.configuration({**positions, joint: positions[joint] + FD_STEP}),
                )
                minus = kin.frame_pose(
                    frame,
                    kin.configuration({**positions, joint: positions[joint] - FD_STEP}),
                )
                linear = (plus[:3, 3] - minus[:3, 3]) / (2 * FD_STEP)
                np.testing.assert_allclose(
                    jac[:3, k], linear, atol=FD_TOL, err_msg=f"{frame}/{joint}"
                )


def test_cancel_stops_the_robot_within_0_2_s(rig) -> None:
    sim, hsr, server = rig
    sim.reset(0)
    _run(sim, server, BasePoseGoal(x_m=0.0, y_m=0.0, yaw_rad=np.pi))
    _run(sim, server, ArmConfigurationGoal(positions=PREGRASP, name="pregrasp"))
    goal = np.array([-1.2, -0.078, SAFE_Z_M])  # far: the arm stretches, the base joins
    server.send_goal(
        FollowMotionGoal(motion=LinearMotion(), goal_world=goal, duration_s=10.0)
    )
    while server.feedback is None or np.linalg.norm(hsr.base_velocity()[:2]) < 0.03:
        assert server.state is GoalState.ACTIVE
        sim.advance(0.05)
    server.cancel()
    assert server.result is not None
    assert server.result.outcome is MotionOutcome.PREEMPTED
    sim.advance(STOP_WITHIN_S)
    assert np.linalg.norm(hsr.base_velocity()[:2]) < STOPPED_MPS
    arm = hsr.joint_velocities(ARM)
    assert np.max(np.abs(arm)) < STOPPED_RADPS
    # It stays stopped.
    sim.advance(0.5)
    assert np.linalg.norm(hsr.base_velocity()[:2]) < STOPPED_MPS


def test_one_pass_pose_and_jacobian_match_the_separate_ones(rig) -> None:
    kin = rig[2].kinematics
    rng = np.random.default_rng(11)
    joints = ("odom_x", "odom_y", "odom_t", *ARM, "head_pan_joint", "head_tilt_joint")
    for _ in range(10):
        positions = {j: float(rng.uniform(-0.6, 0.0)) for j in joints}
        positions["arm_lift_joint"] = float(rng.uniform(0.0, 0.6))
        q = kin.configuration(positions)
        for frame in ("grasp_point", "head_rgbd_sensor"):
            T, jac = kin.pose_and_jacobian(frame, q, joints)
            np.testing.assert_allclose(T, kin.frame_pose(frame, q), atol=1e-12)
            np.testing.assert_allclose(
                jac, kin.frame_jacobian(frame, q, joints), atol=1e-12
            )
