"""``TrialVideo``: an MP4 of a trial for people, from a camera following the robot.

A run observer: after every tick it renders the scene from a free camera that looks
at the robot's base from the side of the scene's overview camera, draws the sim time
and the running node into the frame, and hands it to the video writer; when the
trial is judged, :meth:`TrialVideo.finish` holds the last frame with the verdict
drawn in for a second and closes the file. The frames are written with imageio's
ffmpeg writer (``imageio-ffmpeg``, which ships its ffmpeg binary on PyPI), H.264 in
an MP4 container that standard players read; nothing here encodes video by hand.

The camera only reads the simulation (it renders; it never steps or changes it),
so a trial with a video computes the same as one without.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import cv2
import mujoco
import numpy as np
from numpy.typing import NDArray

from executive.runner import RunResult, RunStart, TickRecord
from world.robot.names import ROBOT_ROOT

if TYPE_CHECKING:
    from executive.trial.record import TrialRecord
    from world.sim import Sim

__all__ = ("TrialVideo",)

#: Frame size [px] (within MuJoCo's default offscreen buffer, 640 x 480).
_WIDTH, _HEIGHT = 640, 480
#: How far the camera stands from the robot's base [m], and how high it looks down.
_DISTANCE_M = 2.6
_ELEVATION_DEG = -28.0
#: How long the verdict stays on screen at the end [s of video].
_VERDICT_S = 1.5


class TrialVideo:
    """Writes an MP4 of a trial: one frame per tick, the verdict at the end.

    Args:
        path: the ``.mp4`` file to write.
        sim: the simulation (rendered, never stepped).
        fps: frames per second of the video; one frame per tick at the tick rate
            plays the trial in real time.
    """

    def __init__(self, path: Path, sim: Sim, *, fps: float) -> None:
        self.path = path
        self._sim = sim
        self._fps = max(1.0, float(fps))
        self._writer: Any = None
        self._camera = mujoco.MjvCamera()
        self._camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self._camera.distance = _DISTANCE_M
        self._camera.elevation = _ELEVATION_DEG
        self._camera.azimuth = self._overview_azimuth_deg()
        self._base = mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_BODY, ROBOT_ROOT)
        self._last: NDArray[np.uint8] | None = None
        self.frames = 0

    def _overview_azimuth_deg(self) -> float:
        cam = self._sim.scene.scene.overview_camera
        dx = cam.target_m[0] - cam.pos_m[0]
        dy = cam.target_m[1] - cam.pos_m[1]
        return math.degrees(math.atan2(dy, dx))

    def on_start(self, start: RunStart) -> None:
        """Open the writer and draw the first frame."""
        import imageio.v2 as imageio

        self._writer = imageio.get_writer(
            str(self.path),
            format="FFMPEG",
            mode="I",
            fps=self._fps,
            codec="libx264",
            pixelformat="yuv420p",
            macro_block_size=16,
            ffmpeg_log_level="error",
        )
        self._frame(start.sim_time_s, "")

    def on_tick(self, record: TickRecord) -> None:
        """One frame: the scene now, the sim time, the running node."""
        node = "" if record.tip is None else record.tip
        self._frame(record.sim_time_s, node)

    def on_finish(self, result: RunResult) -> None:
        """Nothing: the verdict comes with :meth:`finish`."""
        del result

    def finish(self, record: TrialRecord) -> None:
        """Hold the last frame with the verdicts drawn in, and close the file.

        Args:
            record: the judged trial.

        Raises:
            OSError: the file could not be written.
        """
        if self._writer is None:
            return
        frame = self._render()
        referee = record.referee
        verdict = "SUCCESS" if referee.success else f"FAILURE ({referee.reason})"
        robot = (
            "success"
            if record.succeeded
            else (
                "failure"
                if record.failure is None
                else f"failure: {record.failure.reason}"
            )
        )
        colour = (40, 200, 40) if referee.success else (230, 40, 40)
        cv2.rectangle(
            frame, (0, _HEIGHT // 2 - 40), (_WIDTH, _HEIGHT // 2 + 40), (0, 0, 0), -1
        )
        _text(
            frame,
            f"referee: {verdict}",
            (20, _HEIGHT // 2 - 8),
            scale=0.9,
            colour=colour,
            thickness=2,
        )
        _text(
            frame,
            f"robot: {robot}",
            (20, _HEIGHT // 2 + 26),
            scale=0.6,
            colour=(255, 255, 255),
            thickness=1,
        )
        for _ in range(max(1, round(_VERDICT_S * self._fps))):
            self._writer.append_data(frame)
            self.frames += 1
        self.close()

    def close(self) -> None:
        """Close the writer (idempotent)."""
        if self._writer is not None:
            self._writer.close()
            self._writer = None

    def _render(self) -> NDArray[np.uint8]:
        data = self._sim.data
        self._camera.lookat[:] = data.xpos[self._base] + np.array([0.0, 0.0, 0.6])
        renderer = self._sim.renderers.renderer(_WIDTH, _HEIGHT)
        renderer.update_scene(data, self._camera)
        return np.ascontiguousarray(renderer.render(), dtype=np.uint8)

    def _frame(self, sim_time_s: float, node: str) -> None:
        frame = self._render()
        _text(
            frame,
            f"t = {sim_time_s:5.1f} s",
            (12, 28),
            scale=0.7,
            colour=(255, 255, 255),
            thickness=2,
        )
        if node:
            _text(
                frame,
                node,
                (12, _HEIGHT - 16),
                scale=0.55,
                colour=(255, 255, 255),
                thickness=1,
            )
        self._writer.append_data(frame)
        self.frames += 1


def _text(
    frame: NDArray[np.uint8],
    text: str,
    origin: tuple[int, int],
    *,
    scale: float,
    colour: tuple[int, int, int],
    thickness: int,
) -> None:
    # A dark outline under the text keeps it legible on any background.
    for c, t in (((0, 0, 0), thickness + 2), (colour, thickness)):
        cv2.putText(
            frame, text, origin, cv2.FONT_HERSHEY_SIMPLEX, scale, c, t, cv2.LINE_AA
        )
