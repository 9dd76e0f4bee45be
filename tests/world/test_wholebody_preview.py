"""The preview of a follow goal: the server's control law run on the kinematic model.

Two kinds of test: the kinematic robot's integration (speed and position limits,
the base's acceleration ramp) without physics; and the preview against the
simulated HSR running the same goal, which it must match along the way, base
included (the planner predicts collisions from it).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Iterator

import numpy as np
import pytest

from tests.world.test_wholebody import PREGRASP  # the server tests' pregrasp
from world import HSR, HSRKinematics, Sim
from world.robot.names import ARM_JOINTS, BASE_JOINTS
from world.wholebody.goals import FollowMotionGoal, MotionOutcome
from world.wholebody.linear_motion import LinearMotion
from world.wholebody.preview import KinematicRobot
from world.wholebody.server import WholeBodyServer

#: The preview and the simulation agree this well on the grasp point along the
#: way (the simulated servos lag their commands: 5.5 mm at most on this move) [m],
POINT_TOL_M = 0.01
#: ... at the end [m] (measured 0.3 mm) ...
END_TOL_M = 0.002
#: ... and on the base's travel [m] (measured 0.2 mm of 78 mm; the per-waypoint
#: reach check the planner used before put the base 1-3 cm off).
BASE_TOL_M = 0.005


@pytest.fixture(scope="module")
def robot() -> Iterator[tuple[Sim, HSR]]:
    sim = Sim.load("dining_table", "noodle_box")
    yield sim, HSR(sim)
    sim.close()


def kinematic(hsr: HSR, positions: dict[str, float]) -> KinematicRobot:
    kin = HSRKinematics()
    limits = {j: hsr.joint_limits(j) for j in ARM_JOINTS}
    return KinematicRobot(hsr.spec, kin.joint_names, positions, 0.01, limits)


def test_joint_rates_are_clipped_and_stopped_at_the_limits(robot) -> None:
    _sim, hsr = robot
    start = {**PREGRASP, "arm_lift_joint": 0.68}
    model = kinematic(hsr, start)
    vmax = hsr.velocity_limit("arm_roll_joint")
    model.command_joint_velocities({"arm_roll_joint": 10.0, "arm_lift_joint": 1.0})
    model.advance()
    roll, lift = model.joint_positions(["arm_roll_joint", "arm_lift_joint"])
    assert roll == pytest.approx(vmax * 0.01)
    _low, high = hsr.joint_limits("arm_lift_joint")
    assert lift <= high
    assert "arm_lift_joint" in model.pushed or lift < high
    for _ in range(50):
        model.advance()
    assert model.joint_positions(["arm_lift_joint"])[0] == pytest.approx(high)
    assert model.pushed == ("arm_lift_joint",)


def test_the_base_ramps_within_its_acceleration_limit(robot) -> None:
    _sim, hsr = robot
    model = kinematic(hsr, dict(PREGRASP))
    accel = hsr.spec.base.max_linear_acceleration_mps2
    model.command_base_velocity(0.1, 0.0, 0.0)
    model.advance()
    assert model.base_pose().x_m == pytest.approx(accel * 0.01 * 0.01)
    for _ in range(200):
        model.advance()
    # 2 s later: up to speed (0.1 m/s after 0.5 s at 0.2 m/s^2).
    x0 = model.base_pose().x_m
    model.advance()
    assert model.base_pose().x_m - x0 == pytest.approx(0.1 * 0.01)


def test_the_preview_matches_the_simulated_robot_base_included(robot) -> None:
    sim, hsr = robot
    server = WholeBodyServer(sim, hsr)
    try:
        sim.reset(0)
        hsr.command_joint_positions(PREGRASP)
        sim.advance(3.0)
        here = server.grasp_point_world()
        # 40 cm forward: the arm stretches and the base joins (eqs. 3-5).
        goal = FollowMotionGoal(
            motion=LinearMotion(),
            goal_world=here + np.array([0.40, 0.0, -0.05]),
            duration_s=5.0,
            use_base=True,
        )
        kin = server.kinematics
        positions = dict(
            zip(
                kin.joint_names,
                hsr.joint_positions(kin.joint_names).tolist(),
                strict=True,
            )
        )
        preview = server.preview(copy.deepcopy(goal), positions)
        assert preview.outcome is MotionOutcome.SUCCEEDED, preview.message
        x0 = hsr.base_pose().x_m
        server.send_goal(goal)
        executed = []
        while server.result is None:
            sim.advance(server.period_s)
            executed.append(server.grasp_point_world())
        assert server.result.outcome is MotionOutcome.SUCCEEDED
        end = preview.positions(len(preview.states) - 1)
        travel = hsr.base_pose().x_m - x0
        assert travel > 0.02, "the move must make the base join"
        assert end[BASE_JOINTS[0]] - x0 == pytest.approx(travel, abs=BASE_TOL_M)
        n = min(len(executed), len(preview.grasp_points) - 1)
        gap = max(
            float(np.linalg.norm(executed[k] - preview.grasp_points[k + 1]))
            for k in range(n)
        )
        assert gap < POINT_TOL_M
        end_gap = float(np.linalg.norm(executed[-1] - preview.grasp_points[-1]))
        assert end_gap < END_TOL_M
        for j in ARM_JOINTS:
            assert math.isclose(
                end[j], float(hsr.joint_positions([j])[0]), abs_tol=0.01
            ), j
    finally:
        sim.remove_controller(server)


def test_the_arm_command_and_a_full_read_are_the_by_name_ones(robot) -> None:
    _sim, hsr = robot
    kin = HSRKinematics()
    start = {**PREGRASP, "odom_x": 0.3, "odom_t": 0.2}
    by_array, by_name = kinematic(hsr, start), kinematic(hsr, start)
    rates = np.array([0.5, -3.0, 0.2, 7.0, -0.1])  # two past their speed limits
    by_array.command_arm_velocities(rates)
    by_name.command_joint_velocities(dict(zip(ARM_JOINTS, rates.tolist(), strict=True)))
    for _ in range(3):
        by_array.advance()
        by_name.advance()
    full = by_array.joint_positions(kin.joint_names)
    named = [by_name.joint_positions([n])[0] for n in kin.joint_names]
    assert full.tolist() == named
    full[:] = 0.0  # a copy: the robot's state is not the caller's array
    assert by_array.joint_positions(kin.joint_names).tolist() == named
