"""Task trees from YAML, the tick loop in sim time, results, logs, campaigns, CLI.

Notation: a *tree file* is YAML (``docs/trees.md``); :func:`load_tree` validates it
into a frozen :class:`TreeSpec`; :func:`build_tree` turns the spec into py_trees
behaviours; a :class:`Runner` ticks them in lockstep with a simulation in sim
seconds and returns a :class:`RunResult` whose ``failure`` is the typed
:class:`skills.Failure` that made the run fail (``docs/failures.md``). Runs are
recorded to Rerun ``.rrd`` files with :class:`RunRecording` and
:class:`TreeRecorder` and read back with :class:`RecordingReader`.
"""

from common.version import __version__
from executive.blueprint import SIM_TIMELINE, default_blueprint
from executive.builder import build_tree
from executive.decorators import SimTimeout
from executive.errors import (
    EmptyCompositeError,
    ExecutiveError,
    IncludeCycleError,
    IncludeNotFoundError,
    LockstepError,
    RecordingError,
    RunnerError,
    SkillParamsError,
    TickPeriodError,
    TreeArgumentError,
    TreeError,
    TreeKeyError,
    TreePortError,
    TreeValueError,
    UnknownSkillError,
    UnwrittenKeyError,
)
from executive.failures import find_failure, fresh_failures
from executive.recording import RunRecording
from executive.registry import SkillRegistry, default_registry
from executive.rrd_reader import RecordingReader, verify_recording
from executive.runner import (
    Runner,
    RunObserver,
    RunResult,
    RunSettings,
    RunStart,
    SimClock,
    SimLike,
    TickRecord,
)
from executive.tree_recorder import TreeRecorder
from executive.tree_spec import NodeSpec, TreeSpec
from executive.trees import load_tree

__all__ = (
    "SIM_TIMELINE",
    "EmptyCompositeError",
    "ExecutiveError",
    "IncludeCycleError",
    "IncludeNotFoundError",
    "LockstepError",
    "NodeSpec",
    "RecordingError",
    "RecordingReader",
    "RunObserver",
    "RunRecording",
    "RunResult",
    "RunSettings",
    "RunStart",
    "Runner",
    "RunnerError",
    "SimClock",
    "SimLike",
    "SimTimeout",
    "SkillParamsError",
    "SkillRegistry",
    "TickPeriodError",
    "TickRecord",
    "TreeArgumentError",
    "TreeError",
    "TreeKeyError",
    "TreePortError",
    "TreeRecorder",
    "TreeSpec",
    "TreeValueError",
    "UnknownSkillError",
    "UnwrittenKeyError",
    "__version__",
    "build_tree",
    "default_blueprint",
    "default_registry",
    "find_failure",
    "fresh_failures",
    "load_tree",
    "verify_recording",
)
