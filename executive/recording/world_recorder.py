"""``WorldRecorder``: the robot's motion and its camera in the Rerun recording.

Logged (entity roots of :mod:`executive.recording.blueprint`):

* ``plots/joints/<joint>``: arm and head joint positions [m or rad] at every tick;
* ``world/base/position`` at every tick and, at the end, ``world/base/path``;
* at every control step of a follow motion: ``plots/hand/{planned,executed}/{x,y,z}``
  [m], ``plots/wholebody/m_cap`` and ``plots/wholebody/sigma_min`` with the
  server's thresholds ``plots/wholebody/sigma_low`` and ``sigma_high`` as constant
  lines (paper eq. 3), and ``world/hand/{planned,executed}`` as 3-D paths at the end
  (paper Fig. 6);
* at each detection: ``camera/rgb``, ``camera/depth``, the object's point cloud
  ``world/object/points`` and the estimated grasp point ``world/object/estimate``
  (the true pose beside it, ``world/object/true``, is logged by
  :class:`executive.recording.scene_recorder.SceneRecorder`);
* at each base path goal (``move_to``, in a room): the path driven
  ``world/navigation/path`` and the returns of the latest laser scan the robot
  took (the one it planned with) ``world/navigation/laser``;
* when the run fails: the head camera's RGB and depth (``camera/rgb``,
  ``camera/depth``) and the scene's overview camera (``camera/overview``) at that
  moment, and the failure as text (``events/failures``, by the tree recorder).
"""

from __future__ import annotations

import numpy as np
import py_trees
import rerun as rr
from py_trees.common import Access

from executive.recording.blueprint import (
    CAMERA_DEPTH,
    CAMERA_OVERVIEW,
    CAMERA_RGB,
    EVENTS_PLAN,
    PLOT_HAND,
    PLOT_JOINTS,
    PLOT_WHOLEBODY,
    WORLD,
)
from executive.recording.columns import ColumnBuffer
from executive.recording.motion_trace import MotionTrace
from executive.recording.run_recording import RunRecording
from executive.runner import RunResult, RunStart, TickRecord
from skills.keys import GRASP_PLAN, TARGET_POSE
from skills.plan_grasp import GraspPlan
from skills.target import Target
from world import HSR, Sim
from world.robot.names import ARM_JOINTS, HEAD_JOINTS
from world.wholebody.goals import BasePathGoal
from world.wholebody.params import WholeBodyParams
from world.wholebody.server import WholeBodyServer

__all__ = ("WorldRecorder",)

_PLANNED_RGB = (80, 160, 255)
#: The grasp plan's checked path (plan_grasp), before anything moves.
_PLAN_RGB = (255, 200, 40)
_EXECUTED_RGB = (255, 140, 0)
_BASE_RGB = (120, 200, 120)
#: A base path goal's path (move_to) and the base laser's returns.
_NAV_RGB = (60, 200, 220)
_LASER_RGB = (230, 60, 60)
#: Axis colours of the hand path plot: planned light, executed dark, per axis.
_AXIS_RGB = {
    "planned": ((255, 150, 150), (150, 220, 150), (150, 170, 255)),
    "executed": ((200, 0, 0), (0, 140, 0), (0, 40, 220)),
}
_PRISMATIC = frozenset({"arm_lift_joint"})
#: Size of the overview image at a failure [px].
_OVERVIEW_PX = (640, 480)


class WorldRecorder:
    """Logs joints, base, hand paths, whole-body values, detections and failures.

    Args:
        recording: where to log.
        sim: the simulation (for the overview camera at a failure; only read).
        hsr: the robot interface (joint states, odometry, head camera).
        trace: the run's motion trace (add it to the runner's observers before
            this recorder, so it has the tick's samples).
        params: the whole-body server's parameters (``sigma_low``,
            ``sigma_high``).
        server: the whole-body server (its base path goals), or ``None``.
    """

    def __init__(
        self,
        recording: RunRecording,
        *,
        sim: Sim,
        hsr: HSR,
        trace: MotionTrace,
        params: WholeBodyParams,
        server: WholeBodyServer | None = None,
    ) -> None:
        self._rec = recording
        self._server = server
        self._path_goal: object | None = None
        self._sim = sim
        self._hsr = hsr
        self._trace = trace
        self._sigmas = (float(params.sigma_low), float(params.sigma_high))
        self._columns = ColumnBuffer(recording)
        recording.add_close_hook(self._columns.flush)
        self._base: list[list[float]] = []
        self._target: object | None = None
        self._blackboard = py_trees.blackboard.Client(name="world_recorder")
        self._blackboard.register_key(
            key="target", access=Access.READ, remap_to="/" + TARGET_POSE
        )
        self._blackboard.register_key(
            key="plan", access=Access.READ, remap_to="/" + GRASP_PLAN
        )
        self._plan: GraspPlan | None = None

    def on_start(self, start: RunStart) -> None:
        """Name the series and log the starting state."""
        self._base = []
        self._target = None
        self._plan = None
        self._path_goal = None
        self._rec.stream.log(
            f"{WORLD}/base/position",
            rr.Points3D.from_fields(colors=_BASE_RGB, radii=0.02),
            static=True,
        )
        for kind, colors in _AXIS_RGB.items():
            for axis, color in zip("xyz", colors, strict=True):
                self._rec.series(
                    f"{PLOT_HAND}/{kind}/{axis}", [f"{kind} {axis} [m]"], colors=[color]
                )
        for name, label in (
            ("m_cap", "m_cap [1]"),
            ("sigma_min", "sigma_min [1]"),
            ("sigma_low", "sigma_l (arm stops) [1]"),
            ("sigma_high", "sigma_h (base still) [1]"),
        ):
            self._rec.series(f"{PLOT_WHOLEBODY}/{name}", [label])
        for joint in (*ARM_JOINTS, *HEAD_JOINTS):
            unit = "m" if joint in _PRISMATIC else "rad"
            self._rec.series(f"{PLOT_JOINTS}/{joint}", [f"{joint} [{unit}]"])
        self._log_state(start.sim_time_s)

    def on_tick(self, record: TickRecord) -> None:
        """Log this tick's state, the motion since the last tick, a new detection."""
        self._log_motion()
        self._log_state(record.sim_time_s)
        if self._blackboard.exists("target"):
            target = self._blackboard.get("target")
            if isinstance(target, Target) and target is not self._target:
                self._target = target
                self._log_target(target, record.sim_time_s)
        goal = None if self._server is None else self._server.goal
        if isinstance(goal, BasePathGoal) and goal is not self._path_goal:
            self._path_goal = goal
            self._log_base_path(goal, record.sim_time_s)
        if self._blackboard.exists("plan"):
            plan = self._blackboard.get("plan")
            if (
                isinstance(plan, GraspPlan)
                and plan is not self._plan
                and plan.target is self._target
            ):
                self._plan = plan
                self._log_plan(plan)

    def on_finish(self, result: RunResult) -> None:
        """Log the paths as 3-D lines and, after a failure, what the cameras see."""
        self._columns.flush()
        end_s = result.start_sim_time_s + result.sim_time_s
        self._rec.set_time(end_s)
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
        if result.failure is not None:
            self._log_cameras()

    def _log_base_path(self, goal: BasePathGoal, time_s: float) -> None:
        """The path a base goal drives, and the laser's returns as it starts."""
        self._rec.set_time(time_s)
        self._rec.path3d(
            f"{WORLD}/navigation/path",
            [[x, y, 0.02] for x, y in goal.waypoints_xy_m],
            color=_NAV_RGB,
        )
        # The scan the robot planned with; a scan of the recorder's own would
        # draw laser noise and shift the robot's next scans.
        scan = self._hsr.last_laser_scan
        if scan is None:
            return
        points = scan.points_world()
        if len(points):
            z = np.full((len(points), 1), scan.sensor_height_m)
            self._rec.points3d(
                f"{WORLD}/navigation/laser",
                np.hstack([points, z]),
                colors=_LASER_RGB,
                radii_m=0.01,
            )

    def _log_plan(self, plan: GraspPlan) -> None:
        """The chosen approach's checked path and grasp point, and the ranking."""
        self._rec.path3d(f"{WORLD}/plan/path", plan.path_world, color=_PLAN_RGB)
        self._rec.stream.log(
            f"{WORLD}/plan/grasp_point",
            rr.Points3D([plan.grasp_point_world], colors=[_PLAN_RGB], radii=0.012),
        )
        lines = [f"plan: {plan.approach.name} ({plan.primitive})"]
        for p in plan.ranking:
            verdict = (
                "feasible"
                if p.feasible
                else (p.failure.value if p.failure is not None else "not applicable")
            )
            lines.append(f"{p.approach}: {verdict}: {p.message}")
        self._rec.text(EVENTS_PLAN, "\n".join(lines))

    def _log_motion(self) -> None:
        low, high = self._sigmas
        add, scalars = self._columns.add, rr.Scalars.columns
        for sample in self._trace.new_samples:
            fb = sample.feedback
            t = fb.time_s
            for axis, name in enumerate("xyz"):
                add(
                    f"{PLOT_HAND}/planned/{name}",
                    t,
                    scalars,
                    scalars=[fb.planned_world[axis]],
                )
                add(
                    f"{PLOT_HAND}/executed/{name}",
                    t,
                    scalars,
                    scalars=[fb.executed_world[axis]],
                )
            add(f"{PLOT_WHOLEBODY}/m_cap", t, scalars, scalars=[fb.m_cap])
            add(f"{PLOT_WHOLEBODY}/sigma_min", t, scalars, scalars=[fb.sigma_min])
            add(f"{PLOT_WHOLEBODY}/sigma_low", t, scalars, scalars=[low])
            add(f"{PLOT_WHOLEBODY}/sigma_high", t, scalars, scalars=[high])

    def _log_state(self, time_s: float) -> None:
        state = self._hsr.joint_state((*ARM_JOINTS, *HEAD_JOINTS))
        for name, value in state.positions.items():
            self._columns.add(
                f"{PLOT_JOINTS}/{name}", time_s, rr.Scalars.columns, scalars=[value]
            )
        pose = self._hsr.base_pose()
        self._base.append([pose.x_m, pose.y_m, 0.0])
        self._columns.add(
            f"{WORLD}/base/position",
            time_s,
            rr.Points3D.columns,
            positions=[self._base[-1]],
        )

    def _log_target(self, target: Target, tick_s: float) -> None:
        self._rec.set_time(tick_s if target.frame is None else target.frame.time_s)
        if target.frame is not None:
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

    def _log_cameras(self) -> None:
        # Rendering only reads the state: the trial goes on exactly as unrecorded.
        frame = self._hsr.rgbd()
        self._rec.set_time(frame.time_s)
        self._rec.image(CAMERA_RGB, frame.rgb)
        self._rec.depth(CAMERA_DEPTH, frame.depth_m)
        width, height = _OVERVIEW_PX
        overview = self._sim.render(
            self._sim.scene.overview_camera, width=width, height=height
        )
        self._rec.image(CAMERA_OVERVIEW, overview)
