"""Limits shared by the flags and the files that take the same values."""

from __future__ import annotations

__all__ = ("MAX_SEED",)

#: The largest seed a flag or a campaign file takes (numpy's SeedSequence takes any
#: non-negative int; 2**53 keeps seeds what any JSON reader reads exactly).
MAX_SEED = 2**53
