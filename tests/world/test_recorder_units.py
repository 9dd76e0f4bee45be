"""The recorder's parts without the simulator: files, paths, board, angles."""

from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from common import ConfigError, configs_dir
from executive.cli import main
from primitives import load_demonstration
from world import HSRKinematics, load_robot_spec
from world.demonstrator.board import MarkerBoard
from world.demonstrator.path import DemonstratorPath
from world.demonstrator.recorder import (
    R_SITE_GRASP,
    Recording,
    pose_to_xyzrpy,
    write_demonstration_csv,
)
from world.demonstrator.spec import BoardSpec, WaypointSpec, load_demo_spec

#: A board drawn into a 640 x 480 image at 0.5 m is located to 1 mm and 0.3 deg
#: (sub-pixel corners on a sharp, noise-free image).
BOARD_POSITION_TOL_M = 1e-3
BOARD_ANGLE_TOL_DEG = 0.3
#: Interpolation passes through the waypoints to float precision.
WAYPOINT_TOL = 1e-9

DEMOS = configs_dir() / "demos"


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "demo.yaml"
    path.write_text(text)
    return path


GOOD = """name: t
scene: dining_table
object: noodle_box
object_placement: {x_from_near_edge_m: 0.12}
look_at_m: [0.45, 0.0, 0.85]
board_in_grasp: {xyz_m: [0.0, 0.0, 0.12], rpy_deg: [70.0, 0.0, -90.0]}
path:
  - {t_s: 0.0, xyz_m: [0.30, 0.0, 0.84]}
  - {t_s: 1.0, xyz_m: [0.40, 0.0, 0.82]}
"""


def test_shipped_demonstration_files_load() -> None:
    for name in ("grasp_dining", "grasp_coffee"):
        spec = load_demo_spec(DEMOS / f"{name}.yaml")
        assert spec.name == name and spec.rate_hz == 30.0
        assert spec.duration_s > 0 and len(spec.path) >= 2


@pytest.mark.parametrize(
    ("replace", "line", "words"),
    [
        (("  - {t_s: 1.0,", "  - {t_s: 0.0,"), 9, "not after"),
        (("  - {t_s: 0.0,", "  - {t_s: 0.5,"), 8, "not 0"),
        (
            ("look_at_m: [0.45, 0.0, 0.85]", "look_at_m: [0.45, 0.0, 0.85]\nrate: 30"),
            6,
            "unknown key 'rate'",
        ),
        (("rpy_deg: [70.0,", "rpy_deg: [70.0, 1.0,"), 6, "board_in_grasp"),
        (
            (
                "  - {t_s: 1.0, xyz_m: [0.40, 0.0, 0.82]}",
                "  - {t_s: 1.0, xyz_m: [0.4, 0, 0.8], rpy_deg: [0, 0, 170]}",
            ),
            9,
            "turns 170 deg",
        ),
    ],
)
def test_bad_demonstration_files_name_file_and_line(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    replace: tuple[str, str],
    line: int,
    words: str,
) -> None:
    assert replace[0] in GOOD
    path = _write(tmp_path, GOOD.replace(*replace))
    with pytest.raises(ConfigError) as info:
        load_demo_spec(path)
    assert info.value.line == line and words in str(info.value)
    # The command line reports it in one line and exits 2.
    code = main(["demo", "record", str(path), "--out", str(tmp_path / "d.csv")])
    err = capsys.readouterr().err
    assert code == 2 and f"{path}:{line}:" in err and "Traceback" not in err
    assert not (tmp_path / "d.csv").exists()


def test_a_single_waypoint_is_refused(tmp_path: Path) -> None:
    text = GOOD.replace("  - {t_s: 1.0, xyz_m: [0.40, 0.0, 0.82]}\n", "")
    with pytest.raises(ConfigError, match="at least 2") as info:
        load_demo_spec(_write(tmp_path, text))
    assert info.value.line == 7


def test_missing_file_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(["demo", "record", str(tmp_path / "nope.yaml"), "--out", "x.csv"])
    assert code == 2 and "not found" in capsys.readouterr().err


def _waypoints() -> list[WaypointSpec]:
    return [
        WaypointSpec(t_s=0.0, xyz_m=(0.30, 0.08, 0.84), rpy_deg=(0.0, 4.0, 0.0)),
        WaypointSpec(t_s=1.5, xyz_m=(0.36, 0.07, 0.85), rpy_deg=(1.0, 3.0, 2.0)),
        WaypointSpec(t_s=3.0, xyz_m=(0.45, 0.06, 0.83), rpy_deg=(1.5, 2.0, 3.0)),
        WaypointSpec(t_s=6.0, xyz_m=(0.57, 0.05, 0.775), rpy_deg=(0.0, 0.0, 0.0)),
    ]


def test_path_passes_through_waypoints_and_rests_at_the_ends() -> None:
    waypoints = _waypoints()
    path = DemonstratorPath(waypoints)
    for w in waypoints:
        assert np.allclose(path.positions([w.t_s])[0], w.xyz_m, atol=WAYPOINT_TOL)
        angles = path.rotations([w.t_s]).as_euler("xyz", degrees=True)[0]
        assert np.allclose(angles, w.rpy_deg, atol=1e-6)
    h = 1e-4
    for t in (0.0, path.duration_s):
        ahead = path.positions(
            [t + h if t == 0 else t - 2 * h, t + 2 * h if t == 0 else t - h]
        )
        # Velocity and acceleration vanish: the first samples barely move.
        assert np.max(np.abs(ahead - path.positions([t]))) < 1e-9
    # Held outside the path's time span.
    assert np.allclose(
        path.positions([-1.0, 10.0]), [waypoints[0].xyz_m, waypoints[-1].xyz_m]
    )
    poses = path.poses([0.0, 2.0])
    assert poses.shape == (2, 4, 4) and np.allclose(poses[1], path.pose(2.0))


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=7))
def test_path_does_not_overshoot_monotone_waypoints(steps: list[float]) -> None:
    x = np.cumsum(np.abs(steps))  # non-decreasing positions
    waypoints = [
        WaypointSpec(t_s=float(i), xyz_m=(float(v), 0.0, 0.0)) for i, v in enumerate(x)
    ]
    xs = DemonstratorPath(waypoints).positions(np.linspace(0, len(x) - 1, 400))[:, 0]
    assert np.all(np.diff(xs) >= -1e-12)
    assert xs.min() >= x.min() - 1e-12 and xs.max() <= x.max() + 1e-12


def test_pose_to_xyzrpy_is_extrinsic_xyz_and_unwrapped() -> None:
    roll, pitch, yaw = 0.3, -0.2, 1.1
    Rx = Rotation.from_rotvec([roll, 0, 0]).as_matrix()
    Ry = Rotation.from_rotvec([0, pitch, 0]).as_matrix()
    Rz = Rotation.from_rotvec([0, 0, yaw]).as_matrix()
    T = np.eye(4)
    T[:3, :3] = Rz @ Ry @ Rx
    T[:3, 3] = [0.1, 0.2, 0.3]
    assert np.allclose(pose_to_xyzrpy(T)[0], [0.1, 0.2, 0.3, roll, pitch, yaw])
    # Yaw sweeping through +-pi comes out continuous, not wrapped.
    yaws = np.linspace(3.0, 3.3, 7)
    Ts = np.tile(np.eye(4), (7, 1, 1))
    Ts[:, :3, :3] = Rotation.from_euler("z", yaws[:, None]).as_matrix()
    assert np.allclose(pose_to_xyzrpy(Ts)[:, 5], yaws)


def _draw(board: MarkerBoard, T_cam_board: np.ndarray, K: np.ndarray) -> np.ndarray:
    """Render the board's texture into a 640 x 480 image by its homography."""
    face = board.texture()
    h_px, w_px = face.shape[:2]
    w, h = board.spec.plate_size_m
    corners_board = np.array(
        [[-w / 2, h / 2, 0], [w / 2, h / 2, 0], [w / 2, -h / 2, 0], [-w / 2, -h / 2, 0]]
    )
    cam = corners_board @ T_cam_board[:3, :3].T + T_cam_board[:3, 3]
    px = (cam @ K.T)[:, :2] / cam[:, 2:3]
    src = np.array([[0, 0], [w_px, 0], [w_px, h_px], [0, h_px]], np.float32)
    H = cv2.getPerspectiveTransform(src, px.astype(np.float32))
    image = np.full((480, 640, 3), 120, np.uint8)
    warped = cv2.warpPerspective(face, H, (640, 480), flags=cv2.INTER_AREA)
    mask = cv2.warpPerspective(np.full(face.shape[:2], 255, np.uint8), H, (640, 480))
    image[mask > 0] = warped[mask > 0]
    return image


def test_board_pose_from_a_drawn_image() -> None:
    board = MarkerBoard(BoardSpec())
    assert board.marker_ids == tuple(range(12))
    K = np.array([[554.38, 0, 319.5], [0, 554.38, 239.5], [0, 0, 1]])
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", [170.0, 15.0, 5.0], degrees=True).as_matrix()
    T[:3, 3] = [0.03, -0.02, 0.5]
    sighting = board.locate(_draw(board, T, K), K)
    assert sighting is not None and sighting.n_markers == 12
    assert (
        np.linalg.norm(sighting.T_camera_board[:3, 3] - T[:3, 3]) < BOARD_POSITION_TOL_M
    )
    dR = Rotation.from_matrix(T[:3, :3].T @ sighting.T_camera_board[:3, :3])
    assert math.degrees(dR.magnitude()) < BOARD_ANGLE_TOL_DEG
    assert board.locate(np.full((480, 640, 3), 120, np.uint8), K) is None


def test_csv_is_a_demonstration_primitives_can_read(tmp_path: Path) -> None:
    spec = load_demo_spec(DEMOS / "grasp_dining.yaml")
    path = DemonstratorPath(spec.path)
    t = np.linspace(0.0, spec.duration_s, 20)
    poses = path.poses(t)
    recording = Recording(
        spec=spec,
        t_s=t,
        T_base_grasp=poses,
        T_base_grasp_true=poses,
        frame_times_s=np.linspace(0.0, spec.duration_s, 22),
        skipped_times_s=np.array([0.1, 0.2]),
        n_markers=np.full(20, 12),
        reprojection_rms_px=np.zeros(20),
    )
    assert recording.n_skipped == 2 and recording.position_rms_m() == 0.0
    csv = write_demonstration_csv(
        recording, tmp_path / "d.csv", demo_file="configs/demos/grasp_dining.yaml"
    )
    demo = load_demonstration(csv)
    assert demo.dims == ("x", "y", "z", "roll", "pitch", "yaw") and not demo.synthetic
    assert demo.metadata["frame"] == "base_footprint"
    assert "configs/demos/grasp_dining.yaml" in demo.metadata["description"]
    assert "22 taken, 20 with the board, 2 skipped" in demo.metadata["frames"]
    assert np.allclose(demo.y, recording.samples(), atol=1e-6)


def test_grasp_frame_is_level_at_the_sideways_pregrasps(kin: HSRKinematics) -> None:
    robot = load_robot_spec("hsrb")
    for name in ("pregrasp_dining_table", "pregrasp_coffee_table"):
        q = kin.configuration(dict(robot.configuration(name)))
        R_base_site = kin.frame_pose("grasp_point", q)[:3, :3]
        T = np.eye(4)
        T[:3, :3] = R_base_site @ R_SITE_GRASP
        rpy = pose_to_xyzrpy(T)[0, 3:]
        assert np.max(np.abs(rpy)) < math.radians(1.0), (name, np.degrees(rpy))
