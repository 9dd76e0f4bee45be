"""Errors raised by ``executive``: one base, specific subclasses that carry data."""

from __future__ import annotations

__all__ = ("ExecutiveError",)


class ExecutiveError(Exception):
    """Base of every error raised by ``executive``.

    Errors that describe bad user input also derive from
    :class:`common.errors.InputError`, which the command line reports with exit
    code 2.
    """
