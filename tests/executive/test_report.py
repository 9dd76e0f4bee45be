"""Campaign report: Wilson intervals, the table, reasons, agreement, plots."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from executive.campaign import CampaignSpec, summarise, wilson_interval, write_report
from executive.recording.motion_trace import MotionPaths
from executive.trial import TrialError, TrialRecord, TrialRequest
from skills.failure import FailureReason
from tests.executive.campaign_fns import stand_in_record

# Reference values of the Wilson score interval computed by hand (z = 1.96).
WILSON_TOL = 5e-4  # the published tables round to 3-4 digits


@pytest.mark.parametrize(
    ("k", "n", "low", "high"),
    [(122, 150, 0.7435, 0.8680), (0, 10, 0.0, 0.2775), (10, 10, 0.7225, 1.0)],
)
def test_wilson_reference_values(k: int, n: int, low: float, high: float) -> None:
    interval = wilson_interval(k, n)
    assert interval.low == pytest.approx(low, abs=WILSON_TOL)
    assert interval.high == pytest.approx(high, abs=WILSON_TOL)


@given(st.integers(1, 500).flatmap(lambda n: st.tuples(st.integers(0, n), st.just(n))))
def test_wilson_contains_the_estimate(kn: tuple[int, int]) -> None:
    k, n = kn
    interval = wilson_interval(k, n)
    assert 0.0 <= interval.low <= k / n <= interval.high <= 1.0


def _record(
    obj: str, scene: str, i: int, *, ok: bool, robot: str | None, ref: str | None
) -> TrialRecord:
    request = TrialRequest(
        task=Path("t.yaml"),
        scene=scene,
        object=obj,
        seed=i,
        trial_id=f"{scene}/{obj}/{i:02d}",
        index=i,
    )
    record = stand_in_record(request, success=robot is None)
    failure = record.failure
    if failure is not None and robot is not None:
        failure = dataclasses.replace(failure, reason=FailureReason(robot))
    return dataclasses.replace(
        record,
        failure=failure,
        failures_seen=() if failure is None else (failure,),
        referee=dataclasses.replace(record.referee, success=ok, reason=ref),
        paths=MotionPaths(
            t=(0.0, 1.0, 2.0),
            planned=((0.0, 0.0, 0.0),) * 3,
            executed=((0.0, 0.0, 0.0),) * 3,
        ),
    )


def test_report_table_reasons_and_agreement(tmp_path: Path) -> None:
    records = [
        _record("mug", "dining_table", 0, ok=True, robot=None, ref=None),
        _record("mug", "dining_table", 1, ok=False, robot="slip", ref="slip"),
        _record("mug", "dining_table", 2, ok=False, robot="missed_grasp", ref="slip"),
        # The robot believed it succeeded, the referee saw the object fall.
        _record("mug", "coffee_table", 0, ok=False, robot=None, ref="slip"),
        TrialError(
            trial_id="coffee_table/mug/01",
            index=1,
            object="mug",
            scene="coffee_table",
            seed=1,
            error_type="X",
            message="bad",
        ),
    ]
    (tmp_path / "trials.jsonl").write_text(
        "".join(json.dumps(r.to_json()) + "\n" for r in records)
    )
    cells = summarise(records)
    assert cells[("mug", "dining_table")].successes == 1
    assert cells[("mug", "dining_table")].trials == 3
    assert cells[("mug", "coffee_table")].errors == 1
    spec = CampaignSpec(
        name="t",
        task="x",
        scenes=("dining_table", "coffee_table"),
        objects=("mug",),
        seeds=(0, 1, 2),
        reference={"mug": {"dining_table": 7, "coffee_table": 10}},
    )
    text = write_report(tmp_path, spec).read_text()
    assert "| mug | 1 / 3 | 7 / 10 | 0 / 1 (1 err) | 10 / 10 |" in text
    assert "slip x1, missed_grasp x1" in text or "missed_grasp x1, slip x1" in text
    assert "agreed in 3 / 4 trials" in text  # trial cc/0 disagrees on the outcome
    # missed_grasp means not_grasped, so it disagrees with the referee's slip.
    assert "meant the referee's outcome in 1 / 2 trials" in text
    assert (tmp_path / "success_heatmap.png").stat().st_size > 1000
    assert (tmp_path / "paths.png").stat().st_size > 1000
    assert "`coffee_table/mug/01`: X: bad" in text
