"""Errors raised by ``primitives``: one base, specific subclasses that carry data."""

from __future__ import annotations

__all__ = ("PrimitiveError",)


class PrimitiveError(Exception):
    """Base of every error raised by ``primitives``.

    Errors that describe bad user input also derive from
    :class:`common.errors.InputError`, which the command line reports with exit
    code 2.
    """
