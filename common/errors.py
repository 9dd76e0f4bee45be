"""Errors shared by every package: bad user input with a file, a line and the fix."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

__all__ = ("ConfigError", "InputError", "UnknownNameError", "did_you_mean")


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


def did_you_mean(name: str, choices: Iterable[str]) -> str | None:
    """``Did you mean 'X'?`` for the valid choice closest to a misspelt name.

    Args:
        name: what was given.
        choices: the valid names.

    Returns:
        The sentence, or ``None`` when no choice is close.
    """
    import difflib

    close = difflib.get_close_matches(name, list(choices), n=1, cutoff=0.6)
    return f"Did you mean {close[0]!r}?" if close else None


class ConfigError(InputError):
    """A YAML or CSV file that does not match its schema."""


class UnknownNameError(InputError):
    """A name that does not exist: a scene, object, joint, skill, primitive, ...

    ``world`` and ``primitives`` each derive their own (with their package base),
    written once here.

    Args:
        kind: what was looked up ("scene", "object", "joint", "primitive", ...).
        name: the name given.
        available: every valid name of that kind.
        source: the file that defines the valid names, or that named it, if any.
        line: the line in ``source``, if known.
        fix: what to do instead; a default names the kind.
        ordered: keep ``available`` in the given order (dimensions of a
            primitive); by default it is listed sorted.

    Attributes:
        kind, name, available: as given (``available`` sorted unless ``ordered``).
    """

    def __init__(
        self,
        kind: str,
        name: str,
        available: Iterable[str],
        *,
        source: str | Path | None = None,
        line: int | None = None,
        fix: str | None = None,
        ordered: bool = False,
    ) -> None:
        self.kind = kind
        self.name = name
        self.available: tuple[str, ...] = (
            tuple(available) if ordered else tuple(sorted(available))
        )
        super().__init__(
            f"unknown {kind} {name!r}",
            source=source,
            line=line,
            choices=self.available,
            fix=fix
            or did_you_mean(name, self.available)
            or f"Use one of the listed {kind} names",
        )
