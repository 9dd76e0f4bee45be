"""Task trees from YAML, the tick loop in sim time, trials, recordings, campaigns, CLI.

The package is a set of rooms, one per concept; import from them:

- :mod:`executive.trees`: the YAML tree language. :func:`~executive.trees.load_tree`
  validates a tree file (``docs/trees.md``) into a frozen spec,
  :func:`~executive.trees.build_tree` turns it into py_trees behaviours.
- :mod:`executive.trial`: one trial. :func:`~executive.trial.run_trial` resets the
  rig to the seed, ticks the tree with a :class:`~executive.trial.Runner` in sim time
  and has the referee judge the outcome.
- :mod:`executive.recording`: Rerun recordings of runs and reading them back.
- :mod:`executive.campaign`: many trials, resumable results and reports.
- :mod:`executive.commands`: the ``lucy`` subcommands (:mod:`executive.cli`).

This module itself stays light (the ``lucy`` command imports it first): it holds
only the version and the package's errors.
"""

from common.version import __version__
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

__all__ = (
    "EmptyCompositeError",
    "ExecutiveError",
    "IncludeCycleError",
    "IncludeNotFoundError",
    "LockstepError",
    "RecordingError",
    "RunnerError",
    "SkillParamsError",
    "TickPeriodError",
    "TreeArgumentError",
    "TreeError",
    "TreeKeyError",
    "TreePortError",
    "TreeValueError",
    "UnknownSkillError",
    "UnwrittenKeyError",
    "__version__",
)
