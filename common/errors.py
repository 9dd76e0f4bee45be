"""Errors shared by every package: bad user input with a file, a line and the fix."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

__all__ = ("ConfigError", "InputError")


class InputError(Exception):
    """Bad input from a user: a file, a flag or a name that cannot be used.

    The command line turns every ``InputError`` into one message on stderr and exit
    code 2, without a traceback. Package errors that describe bad input derive from
    it as well as from their package base (``PrimitiveError``, ``WorldError``, ...).

    Args:
        problem: what is wrong, in one sentence without a trailing full stop.
        source: the file the input came from, if any.
        line: 1-based line in ``source``, if known.
        choices: the valid values, listed in the message.
        fix: what to change, one sentence.

    Attributes:
        problem, source, line, choices, fix: as given.
    """

    def __init__(
        self,
        problem: str,
        *,
        source: str | Path | None = None,
        line: int | None = None,
        choices: Iterable[str] | None = None,
        fix: str | None = None,
    ) -> None:
        self.problem = problem
        self.source = None if source is None else str(source)
        self.line = line
        self.choices: tuple[str, ...] = tuple(choices) if choices is not None else ()
        self.fix = fix
        super().__init__(self._render())

    def _render(self) -> str:
        where = ""
        if self.source is not None:
            where = self.source if self.line is None else f"{self.source}:{self.line}"
            where += ": "
        text = f"{where}{self.problem}"
        if self.choices:
            text += f"; valid choices: {', '.join(self.choices)}"
        if self.fix:
            text += f". {self.fix}"
        return text


class ConfigError(InputError):
    """A YAML or CSV file that does not match its schema."""
