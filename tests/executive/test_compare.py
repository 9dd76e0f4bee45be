"""Two campaigns on the same seeds: paired counts and the exact McNemar test."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest

from executive.campaign import compare_campaigns, write_report
from executive.cli import main
from executive.trial import TrialRecord, TrialRequest
from tests.executive.campaign_fns import stand_in_record


def _records(outcomes: list[bool], *, seed0: int = 0) -> list[TrialRecord]:
    records = []
    for i, ok in enumerate(outcomes):
        request = TrialRequest(
            task=Path("t.yaml"),
            scene="dining_table",
            object="mug" if i < 10 else "cup",
            seed=seed0 + i,
            trial_id=f"dining_table/{'mug' if i < 10 else 'cup'}/{i:02d}",
            index=i,
        )
        records.append(stand_in_record(request, success=ok))
    return records


def test_paired_counts_and_exact_p() -> None:
    a = _records([False] * 6 + [True] * 4 + [True] * 5)
    b = _records([True] * 6 + [True] * 4 + [True] * 5)
    comparison = compare_campaigns(a, b)
    total = comparison.total
    assert (total.pairs, total.both, total.only_a, total.only_b, total.neither) == (
        15,
        9,
        0,
        6,
        0,
    )
    # Six discordant pairs all one way: p = 2 * 0.5**6 (two-sided binomial).
    assert total.mcnemar_p() == pytest.approx(2 * 0.5**6)
    assert comparison.cells[("mug", "dining_table")].only_b == 6
    assert comparison.cells[("cup", "dining_table")].discordant == 0
    assert compare_campaigns(a, a).total.mcnemar_p() == 1.0


def test_unpaired_and_mismatched_seeds_are_listed_not_counted() -> None:
    a = _records([True, False, True])
    b = _records([True, True])
    b[1] = dataclasses.replace(b[1], seed=99)
    comparison = compare_campaigns(a, b)
    assert comparison.total.pairs == 1
    assert comparison.unpaired_a == ("dining_table/mug/02",)
    assert comparison.seed_mismatches == ("dining_table/mug/01",)


def _write(folder: Path, records: list[TrialRecord]) -> Path:
    folder.mkdir()
    (folder / "trials.jsonl").write_text(
        "".join(json.dumps(r.to_json()) + "\n" for r in records)
    )
    return folder


def test_report_against_another_campaign(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    a = _write(tmp_path / "a", _records([False] * 6 + [True] * 4))
    b = _write(tmp_path / "b", _records([True] * 10))
    text = write_report(a, plots=False, against=b).read_text()
    assert "## Paired comparison: a against b" in text
    assert "6 only in b" in text and "p = 0.0312" in text
    assert main(["report", str(a), "--against", str(b)]) == 0
    assert "exact McNemar p = 0.0312" in capsys.readouterr().out
    assert main(["report", str(a), "--against", str(tmp_path / "none")]) == 2
