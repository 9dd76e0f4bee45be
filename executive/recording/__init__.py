"""Rerun recordings of runs: the recording, its blueprint, observers, reading back.

``run_recording`` (:class:`RunRecording`), ``blueprint`` (entity paths and the
viewer layout) and ``framing`` (where the 3-D view looks first);
``trial_recording`` (:func:`open_trial_recording`: a trial's file and recorders);
the run observers ``tree_recorder`` (node lanes, events), ``scene_recorder`` (the
MuJoCo model's bodies, the object's true pose, contacts), ``sensing_recorder``
(force, gripper and base sensing), ``world_recorder`` (joints, paths, detections,
cameras at a failure) and ``motion_trace`` (planned and executed hand paths);
their pieces ``model_shapes`` (geoms as Rerun shapes), ``contacts`` (contacts with
MuJoCo's forces), ``sampler`` (sampling the Sim between ticks) and ``columns``
(buffered samples written as columns); ``reader``
(reading a recording back, for tests).
"""

# world first: it picks MuJoCo's headless GL backend (MUJOCO_GL) before the modules
# here that use mujoco load it.
import importlib
from typing import TYPE_CHECKING, Any

import world  # noqa: F401

if TYPE_CHECKING:
    from executive.recording.blueprint import (
        CAMERA_DEPTH,
        CAMERA_OVERVIEW,
        CAMERA_RGB,
        EVENTS,
        EVENTS_FAILURES,
        EVENTS_RECOVERY,
        EVENTS_TREE,
        OBJECT_TRUE,
        PLOT_VIEWS,
        PLOTS,
        SIM_TIMELINE,
        TREE_LANES,
        TREE_STATUS,
        TREE_STRUCTURE,
        WORLD,
        WORLD_BODIES,
        WORLD_CONTACTS,
        Framing,
        default_blueprint,
    )
    from executive.recording.columns import ColumnBuffer, ColumnsFactory
    from executive.recording.contacts import (
        CONTACT_KINDS,
        ContactKind,
        Contacts,
        ContactSorter,
    )
    from executive.recording.framing import workspace_framing
    from executive.recording.model_shapes import (
        GeomShape,
        shape_archetype,
    )
    from executive.recording.motion_trace import MotionPaths, MotionTrace, TraceSample
    from executive.recording.reader import (
        RecordingReader,
        TimedText,
        ViewInfo,
        verify_recording,
    )
    from executive.recording.run_recording import (
        RunRecording,
        TextLevel,
        entity_path,
    )
    from executive.recording.sampler import SimSampler
    from executive.recording.scene_recorder import (
        CONTACT_ARROW_M_PER_N,
        SceneRecorder,
        body_entity,
    )
    from executive.recording.sensing_recorder import SENSING_SERIES, SensingRecorder
    from executive.recording.tree_recorder import (
        STATUS_COLORS,
        TreeRecorder,
        lane_entities,
        status_entity,
    )
    from executive.recording.trial_recording import (
        TrialRecording,
        open_trial_recording,
    )
    from executive.recording.world_recorder import (
        WorldRecorder,
    )

#: Where each name below comes from (``model_shapes``, the function, is not among
#: them: the name is its module's, which is what a package attribute of that name
#: is once anything imports the module). A name is imported on first use (PEP 562):
#: importing this package, or a module of it that needs no Rerun (``motion_trace``,
#: which every trial's record uses), does not load Rerun (half a second), which
#: only a run that writes a recording needs.
_SOURCE: dict[str, str] = {
    "CAMERA_DEPTH": "blueprint",
    "CAMERA_OVERVIEW": "blueprint",
    "CAMERA_RGB": "blueprint",
    "EVENTS": "blueprint",
    "EVENTS_FAILURES": "blueprint",
    "EVENTS_RECOVERY": "blueprint",
    "EVENTS_TREE": "blueprint",
    "OBJECT_TRUE": "blueprint",
    "PLOT_VIEWS": "blueprint",
    "PLOTS": "blueprint",
    "SIM_TIMELINE": "blueprint",
    "TREE_LANES": "blueprint",
    "TREE_STATUS": "blueprint",
    "TREE_STRUCTURE": "blueprint",
    "WORLD": "blueprint",
    "WORLD_BODIES": "blueprint",
    "WORLD_CONTACTS": "blueprint",
    "Framing": "blueprint",
    "default_blueprint": "blueprint",
    "ColumnBuffer": "columns",
    "ColumnsFactory": "columns",
    "CONTACT_KINDS": "contacts",
    "ContactKind": "contacts",
    "Contacts": "contacts",
    "ContactSorter": "contacts",
    "workspace_framing": "framing",
    "GeomShape": "model_shapes",
    "shape_archetype": "model_shapes",
    "MotionPaths": "motion_trace",
    "MotionTrace": "motion_trace",
    "TraceSample": "motion_trace",
    "RecordingReader": "reader",
    "TimedText": "reader",
    "ViewInfo": "reader",
    "verify_recording": "reader",
    "RunRecording": "run_recording",
    "TextLevel": "run_recording",
    "entity_path": "run_recording",
    "SimSampler": "sampler",
    "CONTACT_ARROW_M_PER_N": "scene_recorder",
    "SceneRecorder": "scene_recorder",
    "body_entity": "scene_recorder",
    "SENSING_SERIES": "sensing_recorder",
    "SensingRecorder": "sensing_recorder",
    "STATUS_COLORS": "tree_recorder",
    "TreeRecorder": "tree_recorder",
    "lane_entities": "tree_recorder",
    "status_entity": "tree_recorder",
    "TrialRecording": "trial_recording",
    "open_trial_recording": "trial_recording",
    "WorldRecorder": "world_recorder",
}


def __getattr__(name: str) -> Any:
    """The exported ``name``, imported from its module on first use."""
    module = _SOURCE.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


__all__ = (
    "CAMERA_DEPTH",
    "CAMERA_OVERVIEW",
    "CAMERA_RGB",
    "CONTACT_ARROW_M_PER_N",
    "CONTACT_KINDS",
    "EVENTS",
    "EVENTS_FAILURES",
    "EVENTS_RECOVERY",
    "EVENTS_TREE",
    "OBJECT_TRUE",
    "PLOTS",
    "PLOT_VIEWS",
    "SENSING_SERIES",
    "SIM_TIMELINE",
    "STATUS_COLORS",
    "TREE_LANES",
    "TREE_STATUS",
    "TREE_STRUCTURE",
    "WORLD",
    "WORLD_BODIES",
    "WORLD_CONTACTS",
    "ColumnBuffer",
    "ColumnsFactory",
    "ContactKind",
    "ContactSorter",
    "Contacts",
    "Framing",
    "GeomShape",
    "MotionPaths",
    "MotionTrace",
    "RecordingReader",
    "RunRecording",
    "SceneRecorder",
    "SensingRecorder",
    "SimSampler",
    "TextLevel",
    "TimedText",
    "TraceSample",
    "TreeRecorder",
    "TrialRecording",
    "ViewInfo",
    "WorldRecorder",
    "body_entity",
    "default_blueprint",
    "entity_path",
    "lane_entities",
    "open_trial_recording",
    "shape_archetype",
    "status_entity",
    "verify_recording",
    "workspace_framing",
)
