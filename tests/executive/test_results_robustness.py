"""No result is ever lost: kill and resume, damaged lines, two writers, reports."""

from __future__ import annotations

import json
import multiprocessing
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from common import InputError
from executive.campaign import (
    CampaignLock,
    load_campaign,
    plan_trials,
    read_results,
    read_results_checked,
    run_campaign,
    write_report,
)
from executive.campaign.provenance import file_sha256, read_manifest
from executive.campaign.results import DAMAGED_FILE
from executive.cli import main
from tests.executive.campaign_fns import seeded_trial

#: How long the killed campaign may take to write its first lines [s].
FIRST_LINES_S = 60.0


def _campaign(tmp_path: Path, seeds: str = "[0, 1, 2, 3]") -> Path:
    (tmp_path / "task.yaml").write_text("name: t\n")
    path = tmp_path / "c.yaml"
    path.write_text(
        "name: c\ntask: task.yaml\nscenes: [dining_table, coffee_table]\n"
        f"objects: [mug, cup]\nseeds: {seeds}\n"
    )
    return path


def _trials(tmp_path: Path) -> list:
    path = _campaign(tmp_path)
    return list(plan_trials(load_campaign(path), path))


def test_a_damaged_line_anywhere_is_kept_aside_and_its_trial_runs_again(
    tmp_path: Path,
) -> None:
    trials = _trials(tmp_path)
    out = tmp_path / "out"
    run_campaign(trials, out, trial_fn=seeded_trial, progress=False)
    results = out / "trials.jsonl"
    lines = results.read_text().splitlines(keepends=True)
    damaged_id = json.loads(lines[4])["trial_id"]
    lines[4] = '{"trial_id": "dining_table/mug/04", "status": "succ\n'  # not JSON
    lines[7] = '{"trial_id": "x", "status": "success"}\n'  # JSON, not a record
    results.write_text("".join(lines))
    read = read_results_checked(results)
    assert read.damaged == (5, 8)
    assert len(read.records) == len(trials) - 2
    # A report never crashes on it, and says what it skipped.
    text = write_report(out, plots=False).read_text()
    assert "2 damaged line(s)" in text and "line 5, 8" in text
    summary = run_campaign(trials, out, trial_fn=seeded_trial, progress=False)
    assert summary.ran == 2 and summary.damaged_lines == (5, 8)
    ids = [r.trial_id for r in read_results(results)]
    assert sorted(ids) == sorted(t.trial_id for t in trials)
    assert damaged_id in ids
    # The damaged text is kept, with its line number, not lost.
    kept = [json.loads(line) for line in (out / DAMAGED_FILE).read_text().splitlines()]
    assert [k["line"] for k in kept] == [5, 8]
    assert "succ" in kept[0]["text"]
    assert read_results_checked(results).damaged == ()


def test_a_second_campaign_into_the_same_folder_is_refused(tmp_path: Path) -> None:
    out = tmp_path / "out"
    with CampaignLock(out), pytest.raises(InputError, match="in use by another"):
        run_campaign(_trials(tmp_path), out, trial_fn=seeded_trial, progress=False)
    # Released: the next one runs.
    summary = run_campaign(
        _trials(tmp_path), out, trial_fn=seeded_trial, progress=False
    )
    assert summary.ran == 16


def _hold_lock(out: str, ready: multiprocessing.synchronize.Event) -> None:
    with CampaignLock(out):
        ready.set()
        time.sleep(30)


def test_two_writers_in_two_processes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    context = multiprocessing.get_context("spawn")
    ready = context.Event()
    holder = context.Process(target=_hold_lock, args=(str(out), ready))
    holder.start()
    try:
        assert ready.wait(30)
        path = tmp_path / "real.yaml"
        path.write_text(
            "name: r\ntask: tasks/grasp.yaml\nscenes: [dining_table]\n"
            "objects: [mug]\nseeds: [1]\n"
        )
        code = main(["campaign", str(path), "--out", str(out)])
        err = capsys.readouterr().err
        assert code == 2
        assert "in use by another campaign" in err and f'"pid": {holder.pid}' in err
        assert len(err.strip().splitlines()) == 1
    finally:
        holder.terminate()
        holder.join()
    # The holder is gone (killed): the operating system released its lock.
    with CampaignLock(out):
        pass


@pytest.mark.slow
@pytest.mark.ci_scenario
def test_kill_mid_campaign_and_resume_loses_nothing(tmp_path: Path) -> None:
    # A real campaign of real trials, killed (SIGKILL) once it has written some
    # lines, then resumed: every trial ends up in trials.jsonl exactly once.
    path = tmp_path / "c.yaml"
    path.write_text(
        "name: small\ntask: tasks/grasp.yaml\nscenes: [dining_table]\n"
        "objects: [noodle_box]\nseeds: [1, 2, 3]\nmax_sim_time_s: 40\n"
    )
    out = tmp_path / "out"
    command = [
        sys.executable,
        "-m",
        "executive.cli",
        "campaign",
        str(path),
        "--out",
        str(out),
        "--workers",
        "1",
        "--rrd",
        "none",
        "--no-progress",
    ]
    process = subprocess.Popen(
        command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    results = out / "trials.jsonl"
    deadline = time.monotonic() + FIRST_LINES_S
    while time.monotonic() < deadline and process.poll() is None:
        if results.exists() and results.read_text().count("\n") >= 1:
            break
        time.sleep(0.2)
    assert process.poll() is None, "the campaign ended before it could be killed"
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    done = len(read_results(results))
    assert 1 <= done < 3
    again = subprocess.run(command, capture_output=True, text=True, check=False)
    assert again.returncode in (0, 1), again.stderr
    records = read_results(results)
    assert sorted(r.trial_id for r in records) == [
        f"dining_table/noodle_box/{i:02d}" for i in range(3)
    ]
    assert len(results.read_text().splitlines()) == 3
    assert f"({done} already done" in again.stdout
    # Both invocations are in the provenance: the killed one never finished.
    killed, resumed = read_manifest(out)
    assert killed.finished == "" and resumed.finished >= resumed.started
    assert killed.campaign_sha256 == resumed.campaign_sha256 == file_sha256(path)
    assert resumed.seeds == (1, 2, 3) and resumed.workers == 1
    report = (out / "report.md").read_text()
    assert "Run 1:" in report and "(did not finish)" in report and "Run 2:" in report
