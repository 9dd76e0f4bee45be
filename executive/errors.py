"""Errors raised by ``executive``: one base, specific subclasses that carry data."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path

from common.errors import ConfigError, InputError, did_you_mean

__all__ = (
    "DuplicateSkillError",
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
)


class ExecutiveError(Exception):
    """Base of every error raised by ``executive``.

    Errors that describe bad user input also derive from
    :class:`common.errors.InputError`, which the command line reports with exit
    code 2.
    """


class TreeError(ExecutiveError, ConfigError):
    """A task tree file that cannot be loaded; found before the first tick.

    Args:
        problem: what is wrong, one sentence without a trailing full stop.
        name: the offending name (key, skill, file, argument), if any.
        source: the tree file.
        line: 1-based line in ``source``.
        choices: the valid values.
        fix: what to change.

    Attributes:
        name: as given; ``problem``, ``source``, ``line``, ``choices`` and ``fix``
            as on :class:`common.errors.InputError`.
    """

    def __init__(
        self,
        problem: str,
        *,
        name: str | None = None,
        source: str | Path | None = None,
        line: int | None = None,
        choices: Iterable[str] | None = None,
        fix: str | None = None,
    ) -> None:
        self.name = name
        super().__init__(problem, source=source, line=line, choices=choices, fix=fix)


class UnknownSkillError(TreeError):
    """A skill name that is not registered.

    Args:
        name: the offending skill name.
        available: the registered names.
        source: the tree file, when the name came from one.
        line: its line.
    """

    def __init__(
        self,
        name: str,
        available: Iterable[str],
        *,
        source: str | Path | None = None,
        line: int | None = None,
    ) -> None:
        self.available = tuple(available)
        super().__init__(
            f"unknown skill {name!r}"
            + ("" if self.available else " (no skills are registered)"),
            name=name,
            source=source,
            line=line,
            choices=self.available,
            fix=did_you_mean(name, self.available)
            or "Use a registered skill name or register the skill",
        )


class TreeKeyError(TreeError):
    """An unknown key, an unknown node kind, or a missing required key."""


class TreeValueError(TreeError):
    """A value of the wrong type or form (a name, a flag, a blackboard key)."""


class SkillParamsError(TreeError):
    """A skill's ``params:`` that its ``Params`` dataclass rejects."""


class TreePortError(TreeError):
    """An ``in:`` / ``out:`` port that the skill does not declare."""


class UnwrittenKeyError(TreeError):
    """A blackboard key that a node reads and no node writes.

    Args:
        key: the blackboard key.
        reader: path of the node reading it.
        written: the keys some node writes or the run provides.
        source: the tree file of the reader.
        line: the reader's line.
    """

    def __init__(
        self,
        key: str,
        *,
        reader: str,
        written: Iterable[str],
        source: str | Path | None,
        line: int | None,
    ) -> None:
        self.key = key
        self.reader = reader
        super().__init__(
            f"node {reader!r} reads blackboard key {key!r}, which no node writes",
            name=key,
            source=source,
            line=line,
            choices=sorted(written),
            fix="Map the input to a key some node writes (out:), or add the writer",
        )


class IncludeNotFoundError(TreeError):
    """An ``include:`` whose file does not exist.

    Args:
        path: the resolved path that is missing.
        available: the tree files next to it.
        source: the including file.
        line: the include's line.
    """

    def __init__(
        self,
        path: Path,
        available: Iterable[str],
        *,
        source: str | Path | None,
        line: int | None,
    ) -> None:
        self.path = path
        super().__init__(
            f"included tree file not found: {path}",
            name=str(path),
            source=source,
            line=line,
            choices=tuple(available),
            fix="Includes are resolved from the including file's directory",
        )


class IncludeCycleError(TreeError):
    """A tree that includes itself, directly or through other files.

    Args:
        chain: the files from the first to the repeated one.
        source: the file with the include that closes the cycle.
        line: its line.
    """

    def __init__(
        self, chain: Sequence[Path], *, source: str | Path | None, line: int | None
    ) -> None:
        self.chain = tuple(chain)
        super().__init__(
            "include cycle: " + " -> ".join(p.name for p in self.chain),
            name=str(self.chain[-1]),
            source=source,
            line=line,
            fix="Break the cycle: a subtree may not include a file that includes it",
        )


class EmptyCompositeError(TreeError):
    """A sequence, selector or parallel without children."""


class TreeArgumentError(TreeError):
    """A tree argument that is unknown, missing, or substituted but not declared."""


class DuplicateSkillError(ExecutiveError):
    """Two skills registered under one name.

    Args:
        name: the name.
    """

    def __init__(self, name: str) -> None:
        self.name = name
        super().__init__(f"skill {name!r} is registered twice")


class RunnerError(ExecutiveError):
    """The runner was used wrongly (run twice, a context clock off the sim)."""


class LockstepError(RunnerError):
    """The simulation did not advance by the tick period it was asked to.

    Args:
        expected_s: the sim time the runner expected after advancing [s].
        actual_s: the sim time it read [s].
    """

    def __init__(self, expected_s: float, actual_s: float) -> None:
        self.expected_s = expected_s
        self.actual_s = actual_s
        super().__init__(
            f"sim time is {actual_s:.9f} s after advancing, expected "
            f"{expected_s:.9f} s; the tick period must be a whole number of the "
            "simulation's steps"
        )


class TickPeriodError(RunnerError, InputError):
    """A tick period that is not a whole number of the simulation's steps.

    Args:
        tick_period_s: the tick period [s] (1 / tick rate).
        timestep_s: the simulation's physics timestep [s].
    """

    def __init__(self, tick_period_s: float, timestep_s: float) -> None:
        self.tick_period_s = tick_period_s
        self.timestep_s = timestep_s
        steps = tick_period_s / timestep_s
        super().__init__(
            f"tick period {tick_period_s:g} s is {steps:.4g} physics steps of "
            f"{timestep_s:g} s; choose a tick rate whose period is a whole number of "
            "steps"
        )


class RecordingError(ExecutiveError):
    """A Rerun recording that cannot be written, read or verified."""
