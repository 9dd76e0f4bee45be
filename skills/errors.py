"""Errors raised by ``skills``: one base, specific subclasses that carry data."""

from __future__ import annotations

__all__ = ("SkillError",)


class SkillError(Exception):
    """Base of every error raised by ``skills``.

    Errors that describe bad user input also derive from
    :class:`common.errors.InputError`, which the command line reports with exit
    code 2.
    """
