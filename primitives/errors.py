"""Errors raised by ``primitives``: one base, specific subclasses that carry data."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from common.errors import ConfigError, InputError
from common.errors import UnknownNameError as CommonUnknownNameError

__all__ = (
    "DemonstrationError",
    "InvalidArgumentError",
    "LibraryError",
    "MotionNotStartedError",
    "NoMatchingPrimitiveError",
    "PrimitiveError",
    "PrimitiveFileError",
    "UnknownNameError",
    "UnsupportedSchemaError",
)


class PrimitiveError(Exception):
    """Base of every error raised by ``primitives``.

    Errors that describe bad user input also derive from
    :class:`common.errors.InputError`, which the command line reports with exit
    code 2.
    """


class InvalidArgumentError(PrimitiveError, ValueError):
    """A programming error: an array of the wrong shape, a non-finite value, ...

    Raised by the Python API for arguments that no file or flag produced (those
    raise :class:`DemonstrationError` or :class:`PrimitiveFileError`).
    """


class MotionNotStartedError(PrimitiveError, RuntimeError):
    """A stepper was stepped or re-targeted before :meth:`begin`."""


class DemonstrationError(PrimitiveError, ConfigError):
    """A demonstration CSV that cannot be learned from (file, line and the fix).

    Args:
        problem: what is wrong.
        source: the CSV file.
        line: 1-based line of the offending row, if any.
        fix: what to change.
        choices: valid values (e.g. the expected columns), if any.
    """

    def __init__(
        self,
        problem: str,
        *,
        source: str | Path | None,
        line: int | None = None,
        fix: str | None = None,
        choices: Iterable[str] | None = None,
    ) -> None:
        super().__init__(problem, source=source, line=line, fix=fix, choices=choices)


class PrimitiveFileError(PrimitiveError, ConfigError):
    """A primitive YAML file that does not match schema version 1."""


class UnsupportedSchemaError(PrimitiveFileError):
    """A primitive or library file written for another schema version.

    Args:
        found: the ``schema_version`` in the file (``None`` when missing).
        supported: the versions this Lucy reads.
        source: the file.
        line: the line of ``schema_version``.

    Attributes:
        found, supported: as given.
    """

    def __init__(
        self,
        found: object,
        supported: tuple[int, ...],
        *,
        source: str | Path | None,
        line: int | None,
    ) -> None:
        self.found = found
        self.supported = supported
        what = (
            "has no schema_version"
            if found is None
            else f"has schema_version {found!r}, which this Lucy does not read"
        )
        super().__init__(
            what,
            source=source,
            line=line,
            choices=[str(v) for v in supported],
            fix=(
                "Re-learn it with `lucy primitive learn`, or use the Lucy version "
                "that wrote it"
            ),
        )


class LibraryError(PrimitiveError, ConfigError):
    """A primitive library file with a bad rule, reference or file."""


class UnknownNameError(PrimitiveError, CommonUnknownNameError):
    """A skill, primitive or dimension name that does not exist.

    See :class:`common.errors.UnknownNameError` for the arguments; the default fix
    also suggests adding the name to the file.
    """

    def __init__(
        self,
        kind: str,
        name: str,
        available: Iterable[str],
        *,
        source: str | Path | None = None,
        line: int | None = None,
    ) -> None:
        super().__init__(
            kind,
            name,
            available,
            source=source,
            line=line,
            fix=f"Use one of the listed {kind} names or add {name!r} to the file",
            ordered=True,
        )


class NoMatchingPrimitiveError(PrimitiveError, InputError):
    """No rule of a skill in the library matches the context it was asked with.

    Args:
        skill: the skill asked for.
        context: a short description of the context.
        rules: one description per rule of that skill.
        source: the library file.
        line: the line of the skill in ``source``.

    Attributes:
        skill, context, rules: as given.
    """

    def __init__(
        self,
        skill: str,
        context: str,
        rules: Iterable[str],
        *,
        source: str | Path | None,
        line: int | None,
    ) -> None:
        self.skill = skill
        self.context = context
        self.rules: tuple[str, ...] = tuple(rules)
        super().__init__(
            f"no primitive of skill {skill!r} matches the context {context}",
            source=source,
            line=line,
            choices=self.rules,
            fix=(
                "Give the context the values the rules test, or add a rule without "
                "`when` as the last one of the skill"
            ),
        )
