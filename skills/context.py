"""What a skill receives in ``setup``: the clock, the random generator, the world.

Skills never read the wall clock and never create a random generator; both come
from the :class:`SkillContext` the executive hands to every node before the first
tick (STYLE principle 9).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

__all__ = ("Clock", "SkillContext")


@runtime_checkable
class Clock(Protocol):
    """Simulation time, the only time a skill may read."""

    def now(self) -> float:
        """Return the current sim time [s]; constant within one tick."""
        ...


@dataclass(frozen=True, slots=True, kw_only=True)
class SkillContext:
    """The handles every skill may use, fixed for one run.

    The executive builds one context per run and passes it to ``setup`` of every
    node (``node.setup(context=context)``). Skills keep the handles they need and
    check them in :meth:`skills.skill.Skill.on_setup`.

    Attributes:
        clock: sim time; in a run it reads the simulation's own time
            (``executive.runner.SimClock``).
        rng: the run's random generator, seeded from the scenario; the only source
            of randomness a skill may use.

    Extending: the world handles (the HSR interface, the whole-body server,
    perception, the primitive library) are added below as further fields once
    ``world/`` provides them, typed with their classes (imported under
    ``TYPE_CHECKING`` where a cycle threatens). Tests and the executive build
    contexts in one place each (``tests/skills/fakes.py:make_context`` and the run
    command), so a new field is one edit there.
    """

    clock: Clock
    rng: np.random.Generator
    # World handles go here (hsr, server, perception, library) when world/ exists.
