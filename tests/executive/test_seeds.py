"""One trial seed, independent streams per consumer (numpy SeedSequence.spawn)."""

from __future__ import annotations

import numpy as np

from executive.trial import TrialStreams
from executive.trial.rig import cached_rig


def test_the_same_seed_gives_the_same_streams() -> None:
    a, b = TrialStreams.from_seed(7), TrialStreams.from_seed(7)
    assert a.placement_rng().random() == b.placement_rng().random()
    assert a.skills_rng().random() == b.skills_rng().random()
    assert TrialStreams.from_seed(8).placement_rng().random() != (
        a.placement_rng().random()
    )


def test_the_streams_are_not_the_same_stream() -> None:
    streams = TrialStreams.from_seed(101)
    placement = streams.placement_rng().random(64)
    skills = streams.skills_rng().random(64)
    plain = np.random.default_rng(101).random(64)
    # Before the split, placement and skills both drew default_rng(seed).
    assert not np.array_equal(placement, skills)
    assert not np.array_equal(placement, plain)
    assert not np.array_equal(skills, plain)


def test_what_the_skills_draw_does_not_move_the_object() -> None:
    sim = cached_rig("dining_table", "mug").sim
    streams = TrialStreams.from_seed(3)
    first = sim.reset(streams.placement).placement
    # A consumer drawing from its own stream leaves the placement stream alone.
    streams.skills_rng().random(1000)
    again = sim.reset(TrialStreams.from_seed(3).placement).placement
    assert first == again
    assert sim.reset(TrialStreams.from_seed(4).placement).placement != first
