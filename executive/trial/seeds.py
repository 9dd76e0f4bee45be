"""One trial seed, independent random streams: one per consumer.

The trial's one seed is split with :meth:`numpy.random.SeedSequence.spawn` into a
stream for the object placement at reset, one for the skills (RANSAC in detection,
...) and one for the robot's sensor noise (the head camera's depth model), so what
one consumer draws never shifts what another sees: a skill that draws one more
number does not move the object, and a frame more does not change RANSAC's draws.
Children are fixed by their index: the sensing stream was added later as the third
child, which left the first two as they were.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ("TrialStreams",)


@dataclass(frozen=True, slots=True, kw_only=True)
class TrialStreams:
    """The independent random streams of one trial.

    Attributes:
        seed: the trial's seed.
        placement: seeds where the object is placed (:meth:`world.Sim.reset`).
        skills: seeds the skills' generator (``SkillContext.rng``).
        sensing: seeds the robot's sensor noise (:meth:`world.HSR.seed_sensing`).
    """

    seed: int
    placement: np.random.SeedSequence
    skills: np.random.SeedSequence
    sensing: np.random.SeedSequence

    @classmethod
    def from_seed(cls, seed: int) -> TrialStreams:
        """Spawn the streams of a trial from its seed.

        Args:
            seed: the trial's seed (>= 0).

        Returns:
            The streams; the same seed gives the same streams.
        """
        # Children by index: placement 0 and skills 1 as before the sensing stream.
        placement, skills, sensing = np.random.SeedSequence(seed).spawn(3)
        return cls(seed=seed, placement=placement, skills=skills, sensing=sensing)

    def placement_rng(self) -> np.random.Generator:
        """A fresh generator on the placement stream."""
        return np.random.default_rng(self.placement)

    def skills_rng(self) -> np.random.Generator:
        """A fresh generator on the skills' stream."""
        return np.random.default_rng(self.skills)
