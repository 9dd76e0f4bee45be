"""Module-level trial functions for the campaign machinery tests (picklable)."""

from __future__ import annotations

import os
from typing import Any

from executive.campaign.campaign import TrialSpec


def seeded_trial(trial: TrialSpec) -> dict[str, Any]:
    """A deterministic outcome from the seed: tests the machinery, not a trial."""
    success = (trial.seed * 7 + len(trial.object)) % 3 != 0
    return {
        "status": "success" if success else "failure",
        "failure": None
        if success
        else {"reason": "slip", "node": "grasp", "sim_time": 1.0},
        "referee": {"success": success, "reason": None if success else "slip"},
        "sim_time_s": float(trial.seed),
    }


def crashing_trial(trial: TrialSpec) -> dict[str, Any]:
    """Kills its worker process for one trial, raises for another."""
    if trial.trial_id.endswith("/01"):
        os._exit(3)
    if trial.trial_id.endswith("/02"):
        raise RuntimeError("boom in trial 2")
    return seeded_trial(trial)


class Interrupt:
    """Raises KeyboardInterrupt after ``n`` trials, like Ctrl-C mid-campaign."""

    def __init__(self, n: int) -> None:
        self.n = n
        self.calls = 0

    def __call__(self, trial: TrialSpec) -> dict[str, Any]:
        self.calls += 1
        if self.calls > self.n:
            raise KeyboardInterrupt
        return seeded_trial(trial)
