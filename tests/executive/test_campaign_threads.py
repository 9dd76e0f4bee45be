"""Campaign workers share the cores out among their libraries' thread pools."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from executive.campaign import load_campaign, plan_trials, read_results, run_campaign
from executive.campaign.threads import (
    THREAD_VARIABLES,
    available_cores,
    thread_settings,
    worker_environment,
)
from executive.trial import TrialRecord
from tests.executive.campaign_fns import threads_trial


def _trials(tmp_path: Path) -> list:
    path = tmp_path / "c.yaml"
    path.write_text(
        "name: t\ntask: task.yaml\nscenes: [dining_table]\nobjects: [mug]\n"
        "seeds: [0, 1, 2, 3]\n"
    )
    (tmp_path / "task.yaml").write_text("name: t\n")
    return list(plan_trials(load_campaign(path), path))


def _settings(out: Path) -> set[str]:
    return {
        r.tree for r in read_results(out / "trials.jsonl") if isinstance(r, TrialRecord)
    }


def _unset(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in THREAD_VARIABLES:
        monkeypatch.delenv(name, raising=False)


def test_counts_share_the_cores_and_leave_what_the_user_set() -> None:
    assert thread_settings(2, cores=2, environ={}) == dict.fromkeys(
        THREAD_VARIABLES, "1"
    )
    assert set(thread_settings(3, cores=8, environ={}).values()) == {"2"}
    assert set(thread_settings(1, cores=4, environ={}).values()) == {"4"}
    # More workers than cores: still one thread each.
    assert set(thread_settings(5, cores=2, environ={}).values()) == {"1"}
    mine = thread_settings(2, cores=2, environ={"OMP_NUM_THREADS": "3"})
    assert "OMP_NUM_THREADS" not in mine
    assert len(mine) == len(THREAD_VARIABLES) - 1
    with pytest.raises(ValueError, match=">= 1"):
        thread_settings(0, cores=2)


def test_the_environment_is_set_only_while_active(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    _unset(monkeypatch)
    monkeypatch.setenv("OMP_NUM_THREADS", "7")
    with worker_environment({"OMP_NUM_THREADS": "1", "LP_NUM_THREADS": "1"}):
        assert os.environ["LP_NUM_THREADS"] == "1"
        assert os.environ["OMP_NUM_THREADS"] == "7"  # the user's, not overwritten
    assert "LP_NUM_THREADS" not in os.environ
    assert os.environ["OMP_NUM_THREADS"] == "7"


def test_process_pool_workers_get_their_share(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    _unset(monkeypatch)
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "3")
    trials = _trials(tmp_path)
    run_campaign(
        trials, tmp_path / "pool", trial_fn=threads_trial, workers=2, progress=False
    )
    share = str(max(1, available_cores() // 2))
    expected = ",".join(
        f"{name}={'3' if name == 'OPENBLAS_NUM_THREADS' else share}"
        for name in THREAD_VARIABLES
    )
    assert _settings(tmp_path / "pool") == {expected}
    # The campaign's own process is as it was.
    assert all(
        name not in os.environ
        for name in THREAD_VARIABLES
        if name != "OPENBLAS_NUM_THREADS"
    )
    # One worker runs in this process, with its libraries as they loaded.
    run_campaign(trials, tmp_path / "one", trial_fn=threads_trial, progress=False)
    assert _settings(tmp_path / "one") == {
        ",".join(
            f"{name}={'3' if name == 'OPENBLAS_NUM_THREADS' else None}"
            for name in THREAD_VARIABLES
        )
    }


def test_ray_tasks_get_one_thread_each(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    pytest.importorskip("ray")
    _unset(monkeypatch)
    trials = _trials(tmp_path)
    run_campaign(
        trials,
        tmp_path / "ray",
        trial_fn=threads_trial,
        workers=2,
        backend="ray",
        progress=False,
    )
    assert _settings(tmp_path / "ray") == {
        ",".join(f"{name}=1" for name in THREAD_VARIABLES)
    }
