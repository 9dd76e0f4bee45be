"""Recording a demonstration by tracking the demonstrator's marker board.

The robot stands at its scene's start pose and looks at the demonstration's
``look_at_m``; the demonstrator (:class:`world.demonstrator.body.Demonstrator`) moves
the
board along the path in front of the head camera. At a fixed rate (the file's
``rate_hz``, 30 Hz) the recorder takes a head-camera frame through the robot's
interface (:meth:`world.HSR.rgbd`: image, intrinsics and the camera pose from the
robot's kinematics), finds the board (:meth:`MarkerBoard.locate
<world.demonstrator.board.MarkerBoard.locate>`: ArUco markers, solvePnP), and turns
the board pose into the demonstrated grasp frame in the base frame::

    T_base_grasp = inv(T_world_base) @ T_world_camera @ T_camera_board
                   @ inv(T_grasp_board)

with ``T_world_base`` from odometry and ``T_grasp_board`` the file's
``board_in_grasp``. A frame in which the board is not found is skipped and counted;
nothing is interpolated in its place.

Frames are taken at the physics step nearest to each ``k / rate_hz`` (the sim steps
every 5 ms, so a 30 Hz frame is up to 2.5 ms early or late); each sample carries
the sim time of its frame, counted from the start of the path.

The CSV (:func:`write_demonstration_csv`) has the header ``t,x,y,z,roll,pitch,yaw``:
the grasp frame's position [m] in ``base_footprint`` and its orientation as
roll-pitch-yaw [rad], extrinsic x-y-z (Tait-Bryan) angles with
``R = Rz(yaw) Ry(pitch) Rx(roll)``, unwrapped along the recording. (The original
recorder wrote a rotation vector into these columns; these are Euler angles.)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from common import __version__
from world.demonstrator.board import MarkerBoard
from world.demonstrator.body import Demonstrator, build_demo_scene
from world.demonstrator.spec import DemoSpec
from world.errors import WorldConfigError
from world.perception.gaze import look_at
from world.robot.hsr import HSR
from world.robot.kinematics import HSRKinematics
from world.scene.placement import ObjectPlacement
from world.sim import Sim

__all__ = (
    "CSV_COLUMNS",
    "DEMO_FRAME",
    "R_SITE_GRASP",
    "RecorderParams",
    "Recording",
    "pose_to_xyzrpy",
    "record_demonstration",
    "write_demonstration_csv",
)

#: The CSV's columns.
CSV_COLUMNS: tuple[str, ...] = ("t", "x", "y", "z", "roll", "pitch", "yaw")
#: Frame of the recorded poses: the robot's base on the floor.
DEMO_FRAME = "base_footprint"
#: Orientation of the demonstrated grasp frame in the model's ``grasp_point`` site
#: frame: the grasp frame's x axis is the site's z (the approach direction), its z
#: axis the site's x. At the sideways pregrasp configurations the grasp frame is
#: aligned with ``base_footprint`` (roll = pitch = yaw = 0), far from the Euler
#: angles' singularity at pitch +-90 deg.
R_SITE_GRASP: NDArray[np.float64] = np.array(
    [[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]]
)
R_SITE_GRASP.setflags(write=False)


@dataclass(frozen=True, slots=True, kw_only=True)
class RecorderParams:
    """How the recorder runs.

    Attributes:
        settle_s: time for the head to reach its look-at angles before the path
            starts [s].
        min_markers: fewest markers found for a frame to count.
        max_reprojection_rms_px: a board pose reprojecting worse is skipped [px].
    """

    settle_s: float = 1.0
    min_markers: int = 3
    max_reprojection_rms_px: float = 2.0


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Recording:
    """A recorded demonstration, with the demonstrator's true path beside it.

    Attributes:
        spec: the demonstration file.
        t_s: time of each sample from the start of the path [s], (n,).
        T_base_grasp: the tracked grasp frame in the base frame, (n, 4, 4).
        T_base_grasp_true: where the demonstrator's grasp frame really was at
            the same instants (the simulator's ground truth), (n, 4, 4).
        frame_times_s: times of every frame taken, with or without the board
            [s], (m,).
        skipped_times_s: times of the frames in which the board was not found,
            (m - n,) [s].
        n_markers: markers used per sample, (n,).
        reprojection_rms_px: reprojection error per sample [px], (n,).
    """

    spec: DemoSpec
    t_s: NDArray[np.float64]
    T_base_grasp: NDArray[np.float64]
    T_base_grasp_true: NDArray[np.float64]
    frame_times_s: NDArray[np.float64]
    skipped_times_s: NDArray[np.float64]
    n_markers: NDArray[np.int64]
    reprojection_rms_px: NDArray[np.float64]

    def __post_init__(self) -> None:
        for name in (
            "t_s",
            "T_base_grasp",
            "T_base_grasp_true",
            "frame_times_s",
            "skipped_times_s",
            "n_markers",
            "reprojection_rms_px",
        ):
            getattr(self, name).setflags(write=False)

    @property
    def n_frames(self) -> int:
        """Frames taken."""
        return int(self.frame_times_s.size)

    @property
    def n_skipped(self) -> int:
        """Frames without a board pose."""
        return int(self.skipped_times_s.size)

    def samples(self) -> NDArray[np.float64]:
        """``x, y, z, roll, pitch, yaw`` per sample [m, rad], (n, 6)."""
        return pose_to_xyzrpy(self.T_base_grasp)

    def true_samples(self) -> NDArray[np.float64]:
        """The same for the true path, (n, 6)."""
        return pose_to_xyzrpy(self.T_base_grasp_true)

    def position_errors_m(self) -> NDArray[np.float64]:
        """Distance between tracked and true grasp point per sample [m], (n,)."""
        d = self.T_base_grasp[:, :3, 3] - self.T_base_grasp_true[:, :3, 3]
        return np.asarray(np.linalg.norm(d, axis=1))

    def orientation_errors_rad(self) -> NDArray[np.float64]:
        """Angle between tracked and true orientation per sample [rad], (n,)."""
        est = Rotation.from_matrix(self.T_base_grasp[:, :3, :3])
        true = Rotation.from_matrix(self.T_base_grasp_true[:, :3, :3])
        return np.asarray((true.inv() * est).magnitude())

    def position_rms_m(self) -> float:
        """Root mean square position error against the true path [m]."""
        return float(np.sqrt(np.mean(self.position_errors_m() ** 2)))

    def orientation_rms_deg(self) -> float:
        """Root mean square orientation error against the true path [deg]."""
        return math.degrees(float(np.sqrt(np.mean(self.orientation_errors_rad() ** 2))))


def pose_to_xyzrpy(T: NDArray[np.float64]) -> NDArray[np.float64]:
    """Poses (n, 4, 4) as ``x, y, z, roll, pitch, yaw`` rows (n, 6) [m, rad].

    The angles are extrinsic x-y-z Euler angles (``R = Rz(yaw) Ry(pitch)
    Rx(roll)``), unwrapped along the rows so that no column jumps by 2 pi.
    """
    T = np.asarray(T, dtype=np.float64).reshape(-1, 4, 4)
    rpy = Rotation.from_matrix(T[:, :3, :3]).as_euler("xyz")
    rpy = np.unwrap(rpy, axis=0)
    return np.column_stack([T[:, :3, 3], rpy])


def record_demonstration(
    spec: DemoSpec,
    params: RecorderParams | None = None,
    *,
    progress: Callable[[int, int], None] | None = None,
) -> Recording:
    """Record a demonstration in simulation.

    Args:
        spec: the demonstration file.
        params: recorder settings (default :class:`RecorderParams`).
        progress: called with (frames done, frames in all) after each frame, for
            a progress bar (the recorder itself prints nothing).

    Returns:
        The recording.

    Raises:
        UnknownNameError: the file names an unknown scene, object or robot.
        PlacementError: the context object's placement interpenetrates.
        WorldConfigError: ``rate_hz`` is above the physics rate.
    """
    params = params or RecorderParams()
    board = MarkerBoard(
        spec.board,
        min_markers=params.min_markers,
        max_reprojection_rms_px=params.max_reprojection_rms_px,
    )
    p = spec.object_placement
    placement = ObjectPlacement(
        x_from_near_edge_m=p.x_from_near_edge_m,
        y_m=p.y_m,
        yaw_rad=math.radians(p.yaw_deg),
    )
    with Sim(build_demo_scene(spec, board)) as sim:
        if spec.rate_hz * sim.timestep_s > 1.0:
            raise WorldConfigError(
                f"rate_hz {spec.rate_hz:g} is above the physics rate "
                f"{1.0 / sim.timestep_s:g} Hz of scene {spec.scene!r}",
                fix="Lower rate_hz in the demonstration file",
            )
        hsr = HSR(sim)
        sim.reset(spec.seed, placement=placement)
        T_world_base0 = hsr.base_pose().T_world_base
        target = (T_world_base0 @ np.array([*spec.look_at_m, 1.0]))[:3]
        look_at(hsr, HSRKinematics(), target)
        # The path starts once the head has settled; until then the path holds
        # the board at its first pose.
        start = sim.steps_for(params.settle_s, "settle_s")
        demonstrator = Demonstrator(
            sim, spec, T_world_base0, start_time_s=start * sim.timestep_s
        )
        sim.add_controller(demonstrator)
        n_frames = math.floor(spec.duration_s * spec.rate_hz + 1e-9) + 1
        T_grasp_board_inv = np.linalg.inv(demonstrator.T_grasp_board)
        times, est, true, markers, rms, frames, skipped = [], [], [], [], [], [], []
        for k in range(n_frames):
            step = start + round(k / (spec.rate_hz * sim.timestep_s))
            if step > sim.step_index:
                sim.step(step - sim.step_index)
            demonstrator.update(sim.time_s)  # the pose for this very instant
            sim.forward()
            t = demonstrator.path_time_s(sim.time_s)
            frame = hsr.rgbd()
            T_base_world = np.linalg.inv(hsr.base_pose().T_world_base)
            frames.append(t)
            sighting = board.locate(frame.rgb, frame.K)
            if sighting is None:
                skipped.append(t)
                if progress is not None:
                    progress(k + 1, n_frames)
                continue
            times.append(t)
            est.append(
                T_base_world
                @ frame.T_world_camera
                @ sighting.T_camera_board
                @ T_grasp_board_inv
            )
            true.append(
                T_base_world @ demonstrator.T_world_board_actual() @ T_grasp_board_inv
            )
            markers.append(sighting.n_markers)
            rms.append(sighting.reprojection_rms_px)
            if progress is not None:
                progress(k + 1, n_frames)
    return Recording(
        spec=spec,
        t_s=np.array(times, dtype=np.float64),
        T_base_grasp=np.array(est, dtype=np.float64).reshape(-1, 4, 4),
        T_base_grasp_true=np.array(true, dtype=np.float64).reshape(-1, 4, 4),
        frame_times_s=np.array(frames, dtype=np.float64),
        skipped_times_s=np.array(skipped, dtype=np.float64),
        n_markers=np.array(markers, dtype=np.int64),
        reprojection_rms_px=np.array(rms, dtype=np.float64),
    )


def write_demonstration_csv(
    recording: Recording,
    path: str | Path,
    *,
    demo_file: str,
    true_path: bool = False,
) -> Path:
    """Write a recording as a demonstration CSV (``lucy primitive learn`` reads it).

    Args:
        recording: the recording.
        path: the CSV to write (parent directories are created).
        demo_file: the demonstration file it was recorded from, for the header.
        true_path: write the demonstrator's true path instead of the tracked one
            (for comparisons; the header says so).

    Returns:
        The path written.
    """
    spec = recording.spec
    rows = recording.true_samples() if true_path else recording.samples()
    what = (
        "TRUE PATH of the demonstrator (simulator ground truth), " if true_path else ""
    )
    meta = {
        "description": (
            f"{spec.description or spec.name} (recorded from {demo_file} by lucy "
            "demo record)"
        ),
        "frame": DEMO_FRAME,
        "recorded_from": demo_file,
        "recorder": (
            f"lucy demo record (world/demonstrator/recorder.py), lucy {__version__}"
        ),
        "pose": (
            f"{what}the demonstrated grasp frame (x approach, y left, z up at the "
            "sideways grasp) = tracked board pose * inverse(board_in_grasp)"
        ),
        "euler": (
            "roll, pitch, yaw [rad] are extrinsic x-y-z angles, "
            "R = Rz(yaw) Ry(pitch) Rx(roll) (ROS rpy), unwrapped; positions [m]"
        ),
        "rate_hz": f"{spec.rate_hz:g}",
        "frames": (
            f"{recording.n_frames} taken, {recording.t_s.size} with the board, "
            f"{recording.n_skipped} skipped (left out, not interpolated)"
        ),
        "synthetic": "false",
    }
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = [f"# {key}: {value}" for key, value in meta.items()]
    lines.append(",".join(CSV_COLUMNS))
    for t, row in zip(recording.t_s, rows, strict=True):
        lines.append(",".join(f"{v:.6f}" for v in (t, *row)))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
