"""Test doubles for skills: a settable clock and the one place contexts are built."""

from __future__ import annotations

import numpy as np

from skills.context import Clock, SkillContext


class FakeClock:
    """A clock a test sets by hand; it never moves on its own."""

    def __init__(self, start_s: float = 0.0) -> None:
        self.time_s = start_s

    def now(self) -> float:
        return self.time_s

    def advance(self, duration_s: float) -> None:
        self.time_s += duration_s


def make_context(clock: Clock | None = None, *, seed: int = 0) -> SkillContext:
    """Build a context for tests (add new SkillContext fields here only)."""
    return SkillContext(
        clock=clock if clock is not None else FakeClock(),
        rng=np.random.default_rng(seed),
    )
