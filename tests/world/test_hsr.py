"""HSR: the robot-side interface behaves like the real drivers and sensors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from world import HSR, Sim, UnknownNameError
from world.referee import Referee
from world.robot.names import ARM_JOINTS, BASE_JOINTS, GRIPPER_JOINT

SPEED_TOL = 0.01  # [m/s or rad/s] the servos track a steady command closely
RAMP_TOL = 0.02  # [m/s] the applied ramp lags the ideal one by one period at most
POS_TOL = 1e-3  # [m or rad] position commands settle onto their target
WIDTH_TOL_M = 2e-3  # the fingers stop within 2 mm of a commanded opening
TORSO_TOL_M = 1e-3  # the torso equality holds to 1 mm while the lift moves
GRAVITY = 9.81
#: Robot side of the wrist sensor: wrist_roll_link, palm, fingers (facts masses).
HAND_MASS_KG = 0.761692 + 0.15 + 0.043589 + 0.027731 + 0.043956 + 0.020927 + 0.001
FT_TOL_N = 0.1  # static sensor reading: the servo holds still, only rounding


@pytest.fixture(scope="module")
def robot() -> tuple[Sim, HSR, Referee]:
    sim = Sim.load("dining_table", "salt_box")
    return sim, HSR(sim), Referee(sim)


def test_base_command_is_clipped_and_ramped(robot: tuple[Sim, HSR, Referee]) -> None:
    sim, hsr, _ = robot
    sim.reset(0)
    hsr.command_base_velocity(-1.0, 0.0, 0.0)
    np.testing.assert_allclose(hsr.base_velocity_command(), [-0.2, 0.0, 0.0])
    accel = hsr.spec.base.max_linear_acceleration_mps2
    sim.advance(0.5)
    assert hsr.base_velocity()[0] == pytest.approx(-accel * 0.5, abs=RAMP_TOL)
    sim.advance(1.5)
    assert hsr.base_velocity()[0] == pytest.approx(-0.2, abs=SPEED_TOL)
    hsr.stop_base()
    sim.advance(1.5)
    assert np.abs(hsr.base_velocity()).max() < SPEED_TOL


def test_base_command_is_in_the_base_frame(robot: tuple[Sim, HSR, Referee]) -> None:
    sim, hsr, _ = robot
    sim.reset(0)
    sim.set_robot_configuration({"odom_t": math.pi / 2})  # facing world +y
    hsr.command_base_velocity(0.0, 0.1, 0.0)  # to its left: world -x
    sim.advance(2.0)
    pose = hsr.base_pose()
    assert pose.x_m < -0.1 and abs(pose.y_m) < 0.005
    assert pose.yaw_rad == pytest.approx(math.pi / 2, abs=1e-3)
    np.testing.assert_allclose(hsr.base_velocity(), [0.0, 0.1, 0.0], atol=SPEED_TOL)


def test_yaw_rate_is_clipped(robot: tuple[Sim, HSR, Referee]) -> None:
    sim, hsr, _ = robot
    sim.reset(0)
    hsr.command_base_velocity(0.0, 0.0, 5.0)
    sim.advance(2.0)
    assert hsr.base_velocity()[2] == pytest.approx(1.0, abs=SPEED_TOL)


def test_arm_joint_velocity_is_tracked(robot: tuple[Sim, HSR, Referee]) -> None:
    sim, hsr, _ = robot
    sim.reset(0)
    start = hsr.joint_positions(("arm_flex_joint",))[0]
    hsr.command_joint_velocities({"arm_flex_joint": -0.2})
    sim.advance(0.5)
    assert hsr.joint_velocities(("arm_flex_joint",))[0] == pytest.approx(
        -0.2, abs=SPEED_TOL
    )
    sim.advance(0.5)
    hsr.command_joint_velocities({"arm_flex_joint": 0.0})
    sim.advance(0.5)
    moved = hsr.joint_positions(("arm_flex_joint",))[0] - start
    assert moved == pytest.approx(-0.2, abs=POS_TOL)  # the integral of the command


def test_joint_velocity_is_clipped_to_the_limit(
    robot: tuple[Sim, HSR, Referee],
) -> None:
    sim, hsr, _ = robot
    sim.reset(0)
    hsr.command_joint_velocities({"arm_lift_joint": 5.0})
    sim.advance(0.5)
    limit = hsr.velocity_limit("arm_lift_joint")
    assert hsr.joint_velocities(("arm_lift_joint",))[0] == pytest.approx(
        limit, abs=SPEED_TOL
    )


def test_position_command_reaches_within_limits_and_torso_follows(
    robot: tuple[Sim, HSR, Referee],
) -> None:
    sim, hsr, _ = robot
    sim.reset(0)
    goal = {"arm_lift_joint": 0.3, "arm_flex_joint": -0.5, "wrist_flex_joint": -1.0}
    hsr.command_joint_positions(goal)
    peak = 0.0
    for _ in range(300):
        sim.advance(0.01)
        peak = max(peak, abs(hsr.joint_velocities(("arm_lift_joint",))[0]))
        torso = sim.data.qpos[sim.index.qpos_adr("torso_lift_joint")]
        lift = hsr.joint_positions(("arm_lift_joint",))[0]
        assert torso == pytest.approx(0.5 * lift, abs=TORSO_TOL_M)
    got = hsr.joint_positions(tuple(goal))
    np.testing.assert_allclose(got, list(goal.values()), atol=POS_TOL)
    assert peak <= hsr.velocity_limit("arm_lift_joint") + SPEED_TOL


def test_named_configuration_and_head(robot: tuple[Sim, HSR, Referee]) -> None:
    sim, hsr, _ = robot
    sim.reset(0)
    hsr.command_configuration("neutral")
    hsr.command_head(0.3, -0.6)
    sim.advance(3.0)
    q = hsr.joint_state()
    for name, value in hsr.configuration("neutral").items():
        assert q.positions[name] == pytest.approx(value, abs=POS_TOL)
    assert q.positions["head_pan_joint"] == pytest.approx(0.3, abs=POS_TOL)
    assert q.positions["head_tilt_joint"] == pytest.approx(-0.6, abs=POS_TOL)


def test_unknown_joint_command_lists_the_joints(
    robot: tuple[Sim, HSR, Referee],
) -> None:
    _, hsr, _ = robot
    with pytest.raises(UnknownNameError) as info:
        hsr.command_joint_velocities({"odom_x": 0.1})
    assert "arm_flex_joint" in info.value.choices


@pytest.mark.parametrize("width", [0.02, 0.07, 0.12])
def test_gripper_goes_to_a_commanded_width(
    robot: tuple[Sim, HSR, Referee], width: float
) -> None:
    sim, hsr, _ = robot
    sim.reset(0)
    hsr.command_gripper_width(width)
    sim.advance(1.5)
    assert hsr.gripper_width_m() == pytest.approx(width, abs=WIDTH_TOL_M)


def test_gripper_opens_fully_and_closes_on_itself(
    robot: tuple[Sim, HSR, Referee],
) -> None:
    sim, hsr, _ = robot
    sim.reset(0)
    hsr.open_gripper()
    sim.advance(1.5)
    assert hsr.gripper_width_m() == pytest.approx(0.1368, abs=WIDTH_TOL_M)
    hsr.grasp(10.0)
    sim.advance(1.5)
    assert hsr.gripper_width_m() < 0.005  # closed on nothing: the pads meet
    contacts = hsr.finger_contact_forces()
    assert contacts.left_N == pytest.approx(
        0.0, abs=1e-6
    )  # finger on finger is not a touch
    assert contacts.right_N == pytest.approx(0.0, abs=1e-6)
    assert contacts.left_count == 0 and contacts.right_count == 0


def test_wrist_sensor_reads_the_hand_weight(robot: tuple[Sim, HSR, Referee]) -> None:
    sim, hsr, _ = robot
    sim.reset(0)
    # Arm and hand straight up, head level (tilted down, the head would touch the
    # wrist); the sensor's z points back down the arm.
    straight = {"arm_flex_joint": 0.0, "wrist_flex_joint": 0.0, "arm_roll_joint": 0.0}
    sim.set_robot_configuration({**straight, "head_tilt_joint": 0.0})
    hsr.hold()
    sim.advance(0.5)
    force = hsr.wrist_wrench().force_N
    np.testing.assert_allclose(
        force, [0.0, 0.0, -HAND_MASS_KG * GRAVITY], atol=FT_TOL_N
    )


def test_robot_hitting_the_table_is_sensed(robot: tuple[Sim, HSR, Referee]) -> None:
    sim, hsr, referee = robot
    sim.reset(0)
    assert referee.robot_environment_force_N() == 0.0
    hsr.command_base_velocity(0.2, 0.0, 0.0)  # the head meets the table top's edge
    sim.advance(3.5)
    assert referee.robot_environment_force_N() > 10.0
    assert referee.max_robot_table_force_N > 10.0
    sim.reset(0)
    assert referee.max_robot_table_force_N == 0.0


def test_joint_state_has_every_commandable_joint(
    robot: tuple[Sim, HSR, Referee],
) -> None:
    sim, hsr, _ = robot
    sim.reset(0)
    state = hsr.joint_state()
    assert set(state.positions) == {
        *ARM_JOINTS,
        "head_pan_joint",
        "head_tilt_joint",
        GRIPPER_JOINT,
    }
    assert state.time_s == sim.time_s


def test_bumper_senses_what_the_base_runs_into(tmp_path) -> None:
    low = tmp_path / "low.yaml"  # a table top at the base's height
    low.write_text("extends: dining_table\nname: low\ntable: {top_height_m: 0.13}\n")
    with Sim.load(low, "salt_box") as sim:
        hsr = HSR(sim)
        sim.reset(0)
        assert hsr.bumper_force_N() == 0.0  # the wheels on the floor do not count
        hsr.command_base_velocity(0.2, 0.0, 0.0)
        hsr.command_joint_positions({"arm_flex_joint": -1.0})
        sim.advance(2.0)
        assert hsr.bumper_force_N() > 50.0
        # The safety monitor's one read gives what the three reads give.
        joints = ("arm_lift_joint", "arm_flex_joint")
        for _ in range(2):  # the second through the cached addresses
            readings = hsr.safety_readings(joints)
            efforts = hsr.joint_efforts(joints)
            assert readings == [
                *hsr.wrist_force_N().tolist(),
                *(efforts[j] for j in joints),
                hsr.bumper_force_N(),
            ]
        assert all(value != 0.0 for value in readings)  # no idle zeros compared


def test_joint_efforts_carry_the_load_not_the_arm(
    robot: tuple[Sim, HSR, Referee],
) -> None:
    sim, hsr, _ = robot
    sim.reset(0)
    hsr.hold()
    sim.advance(0.5)
    still = hsr.joint_efforts()
    assert set(still) == set(ARM_JOINTS)
    # The servos' gravity compensation carries the arm's own weight.
    assert max(abs(v) for v in still.values()) < 0.5
    # Swinging the shoulder, its servo works against the arm's inertia.
    hsr.command_joint_positions({"arm_flex_joint": -1.0})
    peak = 0.0
    for _ in range(20):
        sim.advance(0.01)
        peak = max(peak, abs(hsr.joint_efforts(("arm_flex_joint",))["arm_flex_joint"]))
    assert peak > 0.3


def test_joint_positions_read_what_the_state_and_odometry_read(
    robot: tuple[Sim, HSR, Referee],
) -> None:
    sim, hsr, _ = robot
    hsr.command_base_velocity(0.1, 0.05, 0.2)
    hsr.command_joint_velocities({"arm_flex_joint": -0.3})
    sim.advance(0.3)
    state = hsr.joint_state()
    pose = hsr.base_pose()
    names = (*BASE_JOINTS, *state.positions)
    for _ in range(2):  # the second read comes through the cached addresses
        got = hsr.joint_positions(names)
        assert got.tolist() == [
            pose.x_m,
            pose.y_m,
            pose.yaw_rad,
            *state.positions.values(),
        ]
    got[0] += 1.0  # a copy, not a view of the state
    assert hsr.base_pose() == pose
    assert hsr.wrist_force_N().tolist() == hsr.wrist_wrench().force_N.tolist()
    with pytest.raises(KeyError):
        hsr.joint_positions(("no_such_joint",))
    hsr.hold()


def test_the_compiled_following_error_limit_is_the_python_loop(
    robot: tuple[Sim, HSR, Referee],
) -> None:
    # Set points pushed far off, near and inside their bands: the compiled clamp
    # writes the same bits as the plain loop, and clamps some of them.
    sim, hsr, _ = robot
    sim.reset(0)
    limit = hsr._drivers.limit
    rng = np.random.default_rng(11)
    data = sim.data
    clamped = 0
    for _ in range(50):
        data.act[:] += rng.normal(0.0, 0.05, data.act.shape)
        before = data.act.copy()
        limit.tick()
        compiled = data.act.copy()
        data.act[:] = before
        limit.tick_reference()
        assert np.array_equal(compiled, data.act)
        clamped += int(np.sum(compiled != before))
    assert clamped > 0
