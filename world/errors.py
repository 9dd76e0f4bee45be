"""Errors raised by ``world``: one base, specific subclasses that carry data."""

from __future__ import annotations

__all__ = ("WorldError",)


class WorldError(Exception):
    """Base of every error raised by ``world``.

    Errors that describe bad user input also derive from
    :class:`common.errors.InputError`, which the command line reports with exit
    code 2.
    """
