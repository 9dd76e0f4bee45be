"""The head RGB-D camera: intrinsics, pose, depth; it sees the object once aligned."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.world.grasping import SHOULDER_Y_M, drive_base_to, look_at
from world import HSR, HSRKinematics, Sim, available_objects
from world.referee import Referee
from world.robot.names import ARM_JOINTS

MIN_PIXELS = 400  # the smallest view of an object (a ball, far) covers ~1400 px
#: The object's pixels have its colour, shaded: the same hue (cosine of the RGB
#: vectors) and 50-110 % of its brightness under the scene's lights.
HUE_COS_MIN = 0.99
SHADE_RANGE = (0.5, 1.1)
PROJECTION_TOL_PX = 1.5  # the centre's projection lands on the object's pixels
DEPTH_TOL_M = 0.005  # depth of a flat, camera-facing surface; render precision
#: Base stand-off from the object after alignment, per table [m] (arm in reach).
STANDOFF_M = {"dining_table": 0.55, "coffee_table": 0.75}
QUICK = {("dining_table", "mug"), ("coffee_table", "sponge"), ("coffee_table", "bowl")}


def _cases() -> list[object]:
    return [
        pytest.param(
            t, o, marks=() if (t, o) in QUICK else (pytest.mark.slow,), id=f"{t}-{o}"
        )
        for t in ("dining_table", "coffee_table")
        for o in available_objects()
    ]


@pytest.mark.parametrize(("table", "name"), _cases())
def test_head_camera_sees_the_object_after_alignment(
    table: str, name: str, kin: HSRKinematics
) -> None:
    with Sim.load(table, name) as sim:
        hsr, referee = HSR(sim), Referee(sim)
        sim.reset(5)
        target = referee.object_position_m()
        base = {
            "odom_x": target[0] - STANDOFF_M[table],
            "odom_y": target[1] - SHOULDER_Y_M,
            "odom_t": 0.0,
        }
        drive_base_to(sim, hsr, base["odom_x"], base["odom_y"])
        arm = dict(zip(ARM_JOINTS, hsr.joint_positions(ARM_JOINTS), strict=True))
        pose = hsr.base_pose()
        actual = {"odom_x": pose.x_m, "odom_y": pose.y_m, "odom_t": pose.yaw_rad}
        pan, tilt = look_at(kin, actual, arm, target)
        hsr.command_head(pan, tilt)
        sim.advance(1.5)
        mask = referee.object_mask()
        assert mask.sum() > MIN_PIXELS
        frame = hsr.rgbd()
        colour = frame.rgb[mask].mean(axis=0)
        expected = 255 * np.asarray(sim.scene.obj.rgba[:3])
        cosine = colour @ expected / (np.linalg.norm(colour) * np.linalg.norm(expected))
        shade = np.linalg.norm(colour) / np.linalg.norm(expected)
        assert cosine > HUE_COS_MIN
        assert SHADE_RANGE[0] < shade < SHADE_RANGE[1]


@pytest.fixture(scope="module")
def box_scene() -> tuple[Sim, HSR, Referee]:
    sim = Sim.load("dining_table", "cookies_box")
    return sim, HSR(sim), Referee(sim)


def test_projection_and_depth_agree_with_the_scene(
    box_scene: tuple[Sim, HSR, Referee],
) -> None:
    sim, hsr, referee = box_scene
    sim.reset(2)
    frame = hsr.rgbd()
    assert frame.rgb.shape == (480, 640, 3) and frame.rgb.dtype == np.uint8
    assert frame.depth_m.shape == (480, 640) and frame.depth_m.dtype == np.float32
    np.testing.assert_allclose(
        frame.K, [[554.3827, 0, 319.5], [0, 554.3827, 239.5], [0, 0, 1]]
    )
    # The centre of the box's face that looks at the robot (its -x face, yawed).
    T_obj = referee.object_pose()
    size = sim.scene.obj.shape.box.size_m  # type: ignore[union-attr]
    centre = T_obj[:3, :3] @ np.array([0.0, 0.0, 0.5 * size[2]]) + T_obj[:3, 3]
    p_cam = np.linalg.inv(frame.T_world_camera) @ np.append(centre, 1.0)
    uv = frame.K @ (p_cam[:3] / p_cam[2])
    u, v = round(uv[0]), round(uv[1])
    mask = referee.object_mask()
    window = mask[v - 1 : v + 2, u - 1 : u + 2]
    assert window.all(), f"projected centre {uv[:2]} is not on the object"
    # Depth along the optical axis of the box's visible surface is in front of
    # its centre by at most half its diagonal footprint.
    assert (
        0.0
        < p_cam[2] - frame.depth_m[v, u]
        < 0.5 * math.hypot(size[0], size[1]) + DEPTH_TOL_M
    )


def test_camera_pose_is_the_optical_frame(
    box_scene: tuple[Sim, HSR, Referee], kin: HSRKinematics
) -> None:
    sim, hsr, _ = box_scene
    sim.reset(2)
    pose = hsr.base_pose()
    joints = dict(hsr.joint_state().positions)
    q = kin.configuration(
        {"odom_x": pose.x_m, "odom_y": pose.y_m, "odom_t": pose.yaw_rad, **joints}
    )
    np.testing.assert_allclose(
        hsr.camera_pose(), kin.frame_pose("head_rgbd_sensor", q), atol=1e-6
    )
    z_axis = hsr.camera_pose()[:3, 2]
    assert z_axis[2] < 0  # looking down at the table
    assert z_axis[0] > 0  # and forward


def test_depth_outside_the_range_reads_zero(
    box_scene: tuple[Sim, HSR, Referee],
) -> None:
    sim, hsr, _ = box_scene
    sim.reset(2)
    hsr.command_head(0.0, 0.5)  # look up: the sky has no return
    sim.advance(1.0)
    frame = hsr.rgbd()
    assert (frame.depth_m[:50] == 0.0).all()
    assert frame.time_s == sim.time_s
