"""Rerun recordings of runs: the recording, its blueprint, observers, reading back.

``run_recording`` (:class:`RunRecording`), ``motion_trace`` (planned and
executed hand paths of every whole-body goal), ``blueprint`` (entity paths and the
viewer layout), ``tree_recorder`` and ``world_recorder`` (run observers that log
the tree and the world), ``reader`` (reading a recording back, for tests).
"""

from executive.recording.blueprint import (
    CAMERA_DEPTH,
    CAMERA_RGB,
    EVENTS,
    EVENTS_FAILURES,
    EVENTS_TREE,
    PLOTS,
    SIM_TIMELINE,
    TREE_STATUS,
    TREE_STRUCTURE,
    WORLD,
    default_blueprint,
)
from executive.recording.motion_trace import MotionPaths, MotionTrace, TraceSample
from executive.recording.reader import (
    RecordingReader,
    TimedText,
    verify_recording,
)
from executive.recording.run_recording import (
    RunRecording,
    TextLevel,
    entity_path,
)
from executive.recording.tree_recorder import (
    STATUS_COLORS,
    TreeRecorder,
    status_entity,
)
from executive.recording.world_recorder import (
    WorldRecorder,
)

__all__ = (
    "CAMERA_DEPTH",
    "CAMERA_RGB",
    "EVENTS",
    "EVENTS_FAILURES",
    "EVENTS_TREE",
    "PLOTS",
    "SIM_TIMELINE",
    "STATUS_COLORS",
    "TREE_STATUS",
    "TREE_STRUCTURE",
    "WORLD",
    "MotionPaths",
    "MotionTrace",
    "RecordingReader",
    "RunRecording",
    "TextLevel",
    "TimedText",
    "TraceSample",
    "TreeRecorder",
    "WorldRecorder",
    "default_blueprint",
    "entity_path",
    "status_entity",
    "verify_recording",
)
