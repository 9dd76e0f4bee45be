"""Campaign machinery: planning, resume, crashes, backends (real trials elsewhere)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from common import ConfigError
from executive.campaign import (
    CampaignSpec,
    load_campaign,
    plan_trials,
    read_results,
    run_campaign,
)
from executive.trial import TrialError, TrialRecord
from tests.executive.campaign_fns import (
    Interrupt,
    crashing_trial,
    pid_trial,
    seeded_trial,
)


def _campaign(tmp_path: Path, seeds: str = "[0, 1, 2, 3]") -> Path:
    (tmp_path / "task.yaml").write_text("name: t\n")
    path = tmp_path / "c.yaml"
    path.write_text(
        "name: c\ntask: task.yaml\nscenes: [dining_table, coffee_table]\n"
        f"objects: [mug, cup]\nseeds: {seeds}\n"
        "reference: {mug: {dining_table: 7, coffee_table: 10}}\n"
    )
    return path


def _plan(tmp_path: Path) -> tuple[CampaignSpec, list]:
    path = _campaign(tmp_path)
    spec = load_campaign(path)
    return spec, list(plan_trials(spec, path))


def _ids(results: list) -> list[str]:
    return sorted(r.trial_id for r in results)


def test_plan_expands_scenes_objects_seeds(tmp_path: Path) -> None:
    _, trials = _plan(tmp_path)
    assert len(trials) == 2 * 2 * 4
    assert trials[0].trial_id == "dining_table/mug/00"
    assert trials[-1].trial_id == "coffee_table/cup/03"
    assert {t.seed for t in trials} == {0, 1, 2, 3}
    assert Path(trials[0].task).is_absolute()


def test_unknown_key_and_missing_task_are_config_errors(tmp_path: Path) -> None:
    path = _campaign(tmp_path)
    path.write_text(path.read_text() + "workers: 3\n")
    with pytest.raises(ConfigError, match="unknown key 'workers'"):
        load_campaign(path)
    path = _campaign(tmp_path)
    path.write_text(path.read_text().replace("task.yaml", "nope.yaml"))
    with pytest.raises(ConfigError, match=r"task file 'nope\.yaml' not found"):
        plan_trials(load_campaign(path), path)


def test_sequential_run_then_resume_skips_finished(tmp_path: Path) -> None:
    _, trials = _plan(tmp_path)
    out = tmp_path / "out"
    first = run_campaign(trials[:5], out, trial_fn=seeded_trial, progress=False)
    assert (first.ran, first.skipped) == (5, 0)
    second = run_campaign(trials, out, trial_fn=seeded_trial, progress=False)
    assert (second.ran, second.skipped) == (len(trials) - 5, 5)
    results = read_results(out / "trials.jsonl")
    assert _ids(results) == sorted(t.trial_id for t in trials)
    lines = (out / "trials.jsonl").read_text().splitlines()
    assert len(lines) == len(trials), "no trial may be run twice"


def test_interrupted_campaign_loses_nothing(tmp_path: Path) -> None:
    _, trials = _plan(tmp_path)
    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        run_campaign(trials, out, trial_fn=Interrupt(6), progress=False)
    assert len(read_results(out / "trials.jsonl")) == 6
    # A kill mid-write leaves half a line: it is dropped and that trial re-run.
    with (out / "trials.jsonl").open("a") as stream:
        stream.write('{"trial_id": "coffee_table/cup/03", "sta')
    summary = run_campaign(trials, out, trial_fn=seeded_trial, progress=False)
    assert summary.skipped == 6
    results = read_results(out / "trials.jsonl")
    assert _ids(results) == sorted(t.trial_id for t in trials)
    for line in (out / "trials.jsonl").read_text().splitlines():
        json.loads(line)


def test_crashed_trials_become_errors_and_the_rest_run(tmp_path: Path) -> None:
    _, trials = _plan(tmp_path)
    trials = [t for t in trials if t.scene == "dining_table" and t.object == "mug"]
    out = tmp_path / "out"
    summary = run_campaign(
        trials, out, trial_fn=crashing_trial, workers=2, progress=False
    )
    by_id = {r.trial_id: r for r in read_results(out / "trials.jsonl")}
    assert set(by_id) == {t.trial_id for t in trials}
    crashed, raised = by_id["dining_table/mug/01"], by_id["dining_table/mug/02"]
    assert isinstance(crashed, TrialError) and crashed.error_type == "WorkerCrashed"
    assert isinstance(raised, TrialError) and raised.message == "boom in trial 2"
    assert isinstance(by_id["dining_table/mug/00"], TrialRecord)
    assert summary.errors == 2
    # Errors are not "finished": a second run retries them.
    again = run_campaign(trials, out, trial_fn=seeded_trial, progress=False)
    assert again.ran == 2


def test_each_cell_runs_in_one_worker(tmp_path: Path) -> None:
    # A worker takes a whole cell (one scene and object): each rig is built once.
    # The cells are scene-major: dining_table/mug, dining_table/cup, coffee_table/..
    _, trials = _plan(tmp_path)
    out = tmp_path / "out"
    run_campaign(trials, out, trial_fn=pid_trial, workers=2, progress=False)
    results = read_results(out / "trials.jsonl")
    assert _ids(results) == sorted(t.trial_id for t in trials)
    workers_of: dict[tuple[str, str], set[int]] = {}
    for r in results:
        workers_of.setdefault((r.scene, r.object), set()).add(r.ticks)
    assert len(workers_of) == 4
    # The last two cells (one per worker) are shared trial by trial.
    first = [("dining_table", "mug"), ("dining_table", "cup")]
    assert all(len(workers_of[cell]) == 1 for cell in first), workers_of


def _outcomes(path: Path) -> dict[str, tuple]:
    return {
        r.trial_id: (r.status, r.seed, r.sim_time_s)
        for r in read_results(path)
        if isinstance(r, TrialRecord)
    }


def test_process_pool_matches_sequential(tmp_path: Path) -> None:
    _, trials = _plan(tmp_path)
    run_campaign(trials, tmp_path / "a", trial_fn=seeded_trial, progress=False)
    run_campaign(
        trials, tmp_path / "b", trial_fn=seeded_trial, workers=2, progress=False
    )
    assert _outcomes(tmp_path / "a" / "trials.jsonl") == _outcomes(
        tmp_path / "b" / "trials.jsonl"
    )


def test_ray_backend_matches_process_pool(tmp_path: Path) -> None:
    pytest.importorskip("ray")
    _, trials = _plan(tmp_path)
    run_campaign(
        trials, tmp_path / "a", trial_fn=seeded_trial, workers=2, progress=False
    )
    run_campaign(
        trials,
        tmp_path / "r",
        trial_fn=seeded_trial,
        workers=2,
        backend="ray",
        progress=False,
    )
    assert _outcomes(tmp_path / "a" / "trials.jsonl") == _outcomes(
        tmp_path / "r" / "trials.jsonl"
    )
