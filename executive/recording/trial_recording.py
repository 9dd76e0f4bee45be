"""One trial's recording: the file, its layout and the recorders, built in one place.

:func:`open_trial_recording` opens the ``.rrd`` with the default blueprint framed on
the scene's workspace and the tree's lanes in preorder, and builds the run observers
that fill it (add them to the runner after the motion trace):

* :class:`executive.recording.tree_recorder.TreeRecorder`: node lanes, events;
* :class:`executive.recording.scene_recorder.SceneRecorder`: the model's bodies,
  the object's true pose, contacts (at the tick period, hold included);
* :class:`executive.recording.sensing_recorder.SensingRecorder`: force, gripper and
  base sensing at the control rate;
* :class:`executive.recording.world_recorder.WorldRecorder`: joints, paths,
  whole-body values, detections and the cameras at a failure.

Every recorder only reads the simulation, so a recorded trial computes exactly what
an unrecorded one does. Close the recording (``recording.close()``) after the
judge's hold: that writes the last samples and detaches the samplers from the Sim.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from py_trees.behaviour import Behaviour

from executive.recording.blueprint import default_blueprint
from executive.recording.framing import workspace_framing
from executive.recording.motion_trace import MotionTrace
from executive.recording.run_recording import RunRecording
from executive.recording.scene_recorder import SceneRecorder
from executive.recording.sensing_recorder import SensingRecorder
from executive.recording.tree_recorder import TreeRecorder, lane_entities
from executive.recording.world_recorder import WorldRecorder
from executive.runner import RunObserver, preorder
from skills.context import RobotHandles
from skills.failure import node_path
from world import Sim
from world.referee import Referee

__all__ = ("TrialRecording", "open_trial_recording")


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class TrialRecording:
    """An open trial recording and the observers that write it.

    Attributes:
        recording: the file; close it after the run and the hold.
        observers: the recorders, in the order to notify them.
    """

    recording: RunRecording
    observers: tuple[RunObserver, ...]


def open_trial_recording(
    path: str | Path,
    *,
    recording_id: str,
    root: Behaviour,
    sim: Sim,
    robot: RobotHandles,
    referee: Referee,
    trace: MotionTrace,
) -> TrialRecording:
    """Open a trial's ``.rrd`` and build its recorders.

    Args:
        path: the file to write (parent folders are created).
        recording_id: identifies the trial (``"grasp-dining_table-mug-3"``).
        root: the built tree (its preorder names the lanes).
        sim: the simulation (only read).
        robot: the robot's handles (sensing and the whole-body server's
            parameters).
        referee: ground truth, for the object's true pose.
        trace: the run's motion trace (already among the runner's observers).

    Returns:
        The recording and its observers.

    Raises:
        executive.errors.RecordingError: the file cannot be created.
    """
    lanes = lane_entities([node_path(node) for node in preorder(root)])
    recording = RunRecording(
        path,
        recording_id=recording_id,
        blueprint=default_blueprint(lanes=lanes, framing=workspace_framing(sim)),
    )
    params = robot.server.params
    try:
        observers: tuple[RunObserver, ...] = (
            TreeRecorder(recording),
            SceneRecorder(recording, sim, referee, fine_period_s=params.period_s),
            SensingRecorder(recording, sim, robot.hsr, params, referee=referee),
            WorldRecorder(
                recording,
                sim=sim,
                hsr=robot.hsr,
                trace=trace,
                params=params,
                server=robot.server,
            ),
        )
    except BaseException:
        recording.close()
        raise
    return TrialRecording(recording=recording, observers=observers)
