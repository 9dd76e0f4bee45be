"""``WorldRecorder``: the robot's side of a run in the Rerun recording.

Logged (entity roots of :mod:`executive.recording.blueprint`):

* ``plots/joints/<joint>``: arm, head and gripper joint positions at every tick;
* ``world/base/position`` and, at the end, ``world/base/path``;
* ``plots/wholebody/m_cap``, ``plots/wholebody/sigma_min`` and
  ``plots/hand/{planned,executed}/{x,y,z}`` at every control step of a motion,
  and ``world/hand/{planned,executed}`` as 3-D paths at the end (paper Fig. 6);
* at each detection: ``camera/rgb``, ``camera/depth``, the object's point cloud
  ``world/object/points``, the estimated grasp point ``world/object/estimate``
  and, for comparison, the true object pose ``world/object/true`` (a frame from the
  referee: logged for the analyst, never shown to the robot).
"""

from __future__ import annotations

import numpy as np
import py_trees
import rerun as rr
from py_trees.common import Access

from executive.recording.blueprint import CAMERA_DEPTH, CAMERA_RGB, PLOTS, WORLD
from executive.recording.motion_trace import MotionTrace
from executive.recording.run_recording import RunRecording
from executive.runner import RunResult, RunStart, TickRecord
from skills.keys import TARGET_POSE
from skills.target import Target
from world import HSR
from world.referee import Referee
from world.robot.names import ARM_JOINTS, GRIPPER_JOINT, HEAD_JOINTS

__all__ = ("WorldRecorder",)

_PLANNED_RGB = (80, 160, 255)
_EXECUTED_RGB = (255, 140, 0)
_BASE_RGB = (120, 200, 120)


class WorldRecorder:
    """Logs joints, base, hand paths, whole-body values and detections.

    Args:
        recording: where to log.
        hsr: the robot interface (joint states, odometry).
        trace: the run's motion trace (add it to the runner's observers before
            this recorder, so it has the tick's samples).
        referee: ground truth, for the true object position next to the estimate.
    """

    def __init__(
        self, recording: RunRecording, hsr: HSR, trace: MotionTrace, referee: Referee
    ) -> None:
        self._rec = recording
        self._hsr = hsr
        self._trace = trace
        self._referee = referee
        self._base: list[list[float]] = []
        self._target: object | None = None
        self._blackboard = py_trees.blackboard.Client(name="world_recorder")
        self._blackboard.register_key(
            key="target", access=Access.READ, remap_to="/" + TARGET_POSE
        )

    def on_start(self, start: RunStart) -> None:
        """Log the starting state."""
        self._base = []
        self._target = None
        self._log_state(start.sim_time_s)

    def on_tick(self, record: TickRecord) -> None:
        """Log this tick's state, the motion since the last tick, a new detection."""
        for sample in self._trace.new_samples:
            fb = sample.feedback
            self._rec.set_time(fb.time_s)
            self._rec.scalar(f"{PLOTS}/wholebody/m_cap", fb.m_cap)
            self._rec.scalar(f"{PLOTS}/wholebody/sigma_min", fb.sigma_min)
            for axis, name in enumerate("xyz"):
                self._rec.scalar(f"{PLOTS}/hand/planned/{name}", fb.planned_world[axis])
                self._rec.scalar(
                    f"{PLOTS}/hand/executed/{name}", fb.executed_world[axis]
                )
        self._log_state(record.sim_time_s)
        if self._blackboard.exists("target"):
            target = self._blackboard.get("target")
            if isinstance(target, Target) and target is not self._target:
                self._target = target
                self._log_target(target)

    def on_finish(self, result: RunResult) -> None:
        """Log the base and hand paths as 3-D lines."""
        self._rec.set_time(result.start_sim_time_s + result.sim_time_s)
        if len(self._base) >= 2:
            self._rec.path3d(f"{WORLD}/base/path", self._base, color=_BASE_RGB)
        arrays = self._trace.arrays()
        if len(arrays["t"]) >= 2:
            self._rec.path3d(
                f"{WORLD}/hand/planned", arrays["planned"], color=_PLANNED_RGB
            )
            self._rec.path3d(
                f"{WORLD}/hand/executed", arrays["executed"], color=_EXECUTED_RGB
            )

    def _log_state(self, time_s: float) -> None:
        self._rec.set_time(time_s)
        state = self._hsr.joint_state((*ARM_JOINTS, *HEAD_JOINTS, GRIPPER_JOINT))
        for name, value in state.positions.items():
            self._rec.scalar(f"{PLOTS}/joints/{name}", value)
        self._rec.scalar(f"{PLOTS}/joints/gripper_width_m", self._hsr.gripper_width_m())
        pose = self._hsr.base_pose()
        self._base.append([pose.x_m, pose.y_m, 0.0])
        self._rec.points3d(f"{WORLD}/base/position", [self._base[-1]], colors=_BASE_RGB)

    def _log_target(self, target: Target) -> None:
        if target.frame is not None:
            self._rec.set_time(target.frame.time_s)
            self._rec.image(CAMERA_RGB, target.frame.rgb)
            self._rec.depth(CAMERA_DEPTH, target.frame.depth_m)
        detection = target.detection
        if detection is not None and len(detection.points_world):
            self._rec.points3d(
                f"{WORLD}/object/points",
                detection.points_world,
                colors=detection.rgb,
                radii_m=0.002,
            )
        self._rec.points3d(
            f"{WORLD}/object/estimate",
            [target.position_world],
            colors=_PLANNED_RGB,
            radii_m=0.01,
        )
        # The true pose (the referee's, for the analyst): a frame with axes at the
        # object's origin, beside the robot's estimate.
        T = self._referee.object_pose()
        self._rec.stream.log(
            f"{WORLD}/object/true",
            rr.Transform3D(translation=T[:3, 3], mat3x3=T[:3, :3]),
            rr.TransformAxes3D(axis_length=0.08),
        )
        self._rec.points3d(
            f"{WORLD}/object/true/origin",
            [np.zeros(3)],
            colors=(255, 60, 60),
            radii_m=0.01,
        )
