"""Real trials through the campaign machinery: backends and resumption agree."""

from __future__ import annotations

from pathlib import Path

import pytest

from executive.campaign import (
    load_campaign,
    plan_trials,
    read_results,
    run_campaign,
    run_campaign_trial,
)
from executive.trial import TrialRecord


def _campaign(tmp_path: Path) -> Path:
    path = tmp_path / "c.yaml"
    path.write_text(
        "name: small\ntask: tasks/grasp.yaml\nscenes: [dining_table]\n"
        "objects: [noodle_box]\nseeds: [3, 4]\nmax_sim_time_s: 60\n"
    )
    return path


def _outcomes(out: Path) -> dict[str, dict]:
    # Everything but the wall times and the recording's path.
    return {
        r.trial_id: r.comparable()
        for r in read_results(out / "trials.jsonl")
        if isinstance(r, TrialRecord)
    }


@pytest.mark.slow
@pytest.mark.ci_scenario
def test_process_pool_ray_and_a_resumed_run_agree(tmp_path: Path) -> None:
    pytest.importorskip("ray")
    path = _campaign(tmp_path)
    trials = plan_trials(load_campaign(path), path)
    assert len(trials) == 2
    pool = run_campaign(
        trials,
        tmp_path / "pool",
        trial_fn=run_campaign_trial,
        workers=2,
        progress=False,
    )
    assert pool.errors == 0
    ray_run = run_campaign(
        trials,
        tmp_path / "ray",
        trial_fn=run_campaign_trial,
        workers=2,
        backend="ray",
        progress=False,
    )
    assert ray_run.errors == 0
    # Resumed: one trial first, then the rest in a second call.
    run_campaign(
        trials[:1], tmp_path / "resumed", trial_fn=run_campaign_trial, progress=False
    )
    again = run_campaign(
        trials, tmp_path / "resumed", trial_fn=run_campaign_trial, progress=False
    )
    assert (again.skipped, again.ran) == (1, 1)
    reference = _outcomes(tmp_path / "pool")
    assert len(reference) == 2
    assert _outcomes(tmp_path / "ray") == reference
    assert _outcomes(tmp_path / "resumed") == reference
