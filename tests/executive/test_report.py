"""Campaign report: Wilson intervals, the table, reasons, agreement, plots."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from common import InputError
from executive.campaign import (
    CampaignSpec,
    load_campaign,
    resolve_task,
    summarise,
    wilson_interval,
    write_report,
)
from executive.campaign.agreement import collision_agreement
from executive.campaign.provenance import file_sha256, read_manifest, record_run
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


def _cell(obj: str, scene: str, successes: int, n: int = 10) -> list[TrialRecord]:
    return [
        _record(
            obj,
            scene,
            i,
            ok=i < successes,
            robot=None if i < successes else "slip",
            ref=None if i < successes else "slip",
        )
        for i in range(n)
    ]


def _write(tmp_path: Path, records: list[TrialRecord]) -> None:
    (tmp_path / "trials.jsonl").write_text(
        "".join(json.dumps(r.to_json()) + "\n" for r in records)
    )


def test_distance_from_the_paper_and_cells_beyond_noise(tmp_path: Path) -> None:
    records = [
        *_cell("mug", "dining_table", 0),  # paper 10: far beyond ten trials' noise
        *_cell("mug", "coffee_table", 6),  # paper 8: within it
        *_cell("cup", "dining_table", 9),  # paper 9
        *_cell("cup", "coffee_table", 10),  # paper 7
    ]
    _write(tmp_path, records)
    spec = CampaignSpec(
        name="t",
        task="x",
        scenes=("dining_table", "coffee_table"),
        objects=("mug", "cup"),
        seeds=tuple(range(10)),
        reference={
            "mug": {"dining_table": 10, "coffee_table": 8},
            "cup": {"dining_table": 9, "coffee_table": 7},
        },
    )
    text = write_report(tmp_path, spec).read_text()
    assert "| mug | 0 / 10 * | 10 / 10 | 6 / 10 | 8 / 10 |" in text
    assert "| cup | 9 / 10 | 9 / 10 | 10 / 10 | 7 / 10 |" in text
    # 10 + 2 + 0 + 3
    assert "the sum over the 4 cells of |ours - paper| is **15** successes" in text
    assert "mug on dining_table (p = " in text
    assert "Uncertainty per cell" in text and "[0.24, 0.76]" in text
    assert (tmp_path / "difference_heatmap.png").stat().st_size > 1000


def _collision(i: int, *, stopped: bool, force_N: float, strong: bool) -> TrialRecord:
    record = _record(
        "mug",
        "dining_table",
        i,
        ok=False,
        robot="collision" if stopped else "slip",
        ref="collision" if strong else "not_grasped",
    )
    return dataclasses.replace(
        record,
        referee=dataclasses.replace(record.referee, max_table_force_N=force_N),
    )


def test_collision_agreement_counts_false_and_missed_stops(tmp_path: Path) -> None:
    records = [
        _collision(0, stopped=True, force_N=120.0, strong=True),  # agreed
        _collision(1, stopped=True, force_N=25.0, strong=False),  # light touch
        _collision(2, stopped=True, force_N=0.0, strong=False),  # nothing touched
        _collision(3, stopped=False, force_N=60.0, strong=True),  # missed
        _collision(4, stopped=False, force_N=0.0, strong=False),  # no collision
    ]
    hits = collision_agreement(records)
    assert (hits.agreed, hits.false_light, hits.false_none, hits.missed) == (
        1,
        1,
        1,
        1,
    )
    assert hits.stops == 3 and hits.strong == 2
    assert hits.missed_ids == ("dining_table/mug/03",)
    _write(tmp_path, records)
    text = write_report(tmp_path).read_text()
    stops = "| robot stopped | 1 | 2 without a strong collision (1 on a lighter touch"
    assert stops in text
    assert "1 without robot-furniture contact) |" in text
    assert "| robot did not stop | 1 missed stops | 1 |" in text
    assert "Missed stops: `dining_table/mug/03`." in text
    # Grasp agreement stays its own section.
    assert text.index("### Grasp outcome") < text.index("### Collisions")


def test_provenance_without_and_with_a_manifest(tmp_path: Path) -> None:
    records = _cell("mug", "dining_table", 5)
    _write(tmp_path, records)
    text = write_report(tmp_path).read_text()
    assert "No campaign.json" in text
    assert "task `t.yaml`" in text and "commit `" in text
    campaign = tmp_path / "c.yaml"
    campaign.write_text(
        "name: c\ntask: tasks/grasp.yaml\nscenes: [dining_table]\n"
        "objects: [mug]\nseeds: [3, 4]\nargs: {correction: extent}\n"
    )
    spec = load_campaign(campaign)
    stamp = record_run(
        tmp_path,
        spec,
        campaign_file=campaign,
        task=resolve_task(spec, campaign),
        library=None,
        workers=2,
        backend="process",
        limit=None,
    )
    with stamp as run:
        assert read_manifest(tmp_path)[-1].finished == ""  # written before trials
    (done,) = read_manifest(tmp_path)
    assert done.started == run.started and done.finished >= run.started
    assert done.campaign_sha256 == file_sha256(campaign)
    assert done.task == "configs/tasks/grasp.yaml" and done.seeds == (3, 4)
    assert done.cores >= 1 and done.commit
    text = write_report(tmp_path).read_text()
    assert f"`{campaign}` (SHA-256 `{done.campaign_sha256[:16]}`)" in text
    assert "arguments: correction=extent" in text
    assert "- Seeds: 3, 4" in text
    assert "2 worker(s) (process) on" in text
    # A damaged manifest is a clear error, not a traceback.
    (tmp_path / "campaign.json").write_text("{not json")
    with pytest.raises(InputError, match=r"campaign\.json: not a campaign manifest"):
        write_report(tmp_path)


def _planned(
    i: int, *, ok: bool, predicted: str | None, approach: str = "sideways"
) -> TrialRecord:
    record = _record(
        "mug",
        "dining_table",
        i,
        ok=ok,
        robot=None if ok else "slip",
        ref=None if ok else "slip",
    )
    plan = {"approach": approach, "primitive": "p", "predicted_failure": predicted}
    return dataclasses.replace(record, grasp_plan=plan)


def test_planning_predictions_against_outcomes(tmp_path: Path) -> None:
    from executive.campaign.planning import planning_stats

    refused = _record(
        "mug", "dining_table", 9, ok=False, robot="unreachable", ref="not_grasped"
    )
    refused = dataclasses.replace(
        refused,
        failure=dataclasses.replace(refused.failure, node="pick_up/plan_grasp"),
    )
    records = [
        _planned(0, ok=False, predicted="predicted_collision"),  # true positive
        _planned(1, ok=False, predicted="unreachable", approach="top_down"),  # TP
        _planned(2, ok=True, predicted="predicted_collision"),  # false positive
        _planned(3, ok=False, predicted=None),  # false negative
        _planned(4, ok=True, predicted=None),  # true negative
        _planned(5, ok=True, predicted=None),  # true negative
        refused,
        _record("mug", "dining_table", 7, ok=True, robot=None, ref=None),  # no plan
    ]
    stats = planning_stats(records)
    assert stats is not None
    assert (stats.true_positive, stats.false_positive) == (2, 1)
    assert (stats.false_negative, stats.true_negative) == (1, 2)
    assert stats.precision == pytest.approx(2 / 3)
    assert stats.recall == pytest.approx(2 / 3)
    assert stats.planned == 7
    assert stats.approaches == {"sideways": 5, "top_down": 1}
    assert stats.refused == {"unreachable": 1}
    _write(tmp_path, records)
    text = write_report(tmp_path).read_text()
    assert "| predicted to fail | 2 | 1 |" in text
    assert "Precision of the predicted failures 0.67, recall 0.67" in text
    # A campaign without planning has no such section.
    plain = tmp_path / "plain"
    plain.mkdir()
    _write(plain, [_record("mug", "dining_table", 0, ok=True, robot=None, ref=None)])
    assert "Grasp planning" not in write_report(plain).read_text()


def _recovered(
    i: int, attempts: list[tuple[str, str]], *, ok: bool, robot_ok: bool
) -> TrialRecord:
    from skills.failure import RecoveryAttempt

    record = _record(
        "mug",
        "dining_table",
        i,
        ok=ok,
        robot=None if robot_ok else attempts[0][0],
        ref=None if ok else "slip",
    )
    steps = tuple(
        RecoveryAttempt(
            recover="pick_up",
            attempt=k + 1,
            reason=FailureReason(reason),
            failed_node="pick_up/pick/grasp",
            message="m",
            branch=f"pick_up/{branch}",
            started_s=10.0 * k,
            ended_s=10.0 * k + 4.0,
            outcome="helped" if (k == len(attempts) - 1 and robot_ok) else "failed",
        )
        for k, (reason, branch) in enumerate(attempts)
    )
    seen = tuple(
        dataclasses.replace(
            record.failure or stand_in_record(record.request(), success=False).failure,
            reason=FailureReason(r),
        )
        for r, _ in attempts
    )
    return dataclasses.replace(record, recoveries=steps, failures_seen=seen)


def test_recovery_section_counts_per_reason_and_false_successes(
    tmp_path: Path,
) -> None:
    from executive.campaign.recovery import recovery_stats

    records = [
        # missed grasp, regrasp helped
        _recovered(0, [("missed_grasp", "regrasp_centre")], ok=True, robot_ok=True),
        # slip, regrasp failed with a collision, collision recovery helped
        _recovered(
            1,
            [("slip", "regrasp_fallen"), ("collision", "regrasp_clear")],
            ok=True,
            robot_ok=True,
        ),
        # unreachable, realign failed: the run fails
        _recovered(2, [("unreachable", "realign")], ok=False, robot_ok=False),
        # no recovery needed, but the robot's success is refuted: a false success
        _record("mug", "dining_table", 3, ok=False, robot=None, ref="slip"),
        _record("mug", "dining_table", 4, ok=True, robot=None, ref=None),
    ]
    stats = recovery_stats(records)
    assert stats is not None
    assert (stats.with_recovery, stats.recovered, stats.successes) == (3, 2, 3)
    assert stats.attempts == (2, 3, 1)
    assert stats.attempts_per_success == pytest.approx(2.0)
    assert stats.false_successes == ("dining_table/mug/03",)
    assert stats.by_reason["missed_grasp"].helped == 1
    assert stats.by_reason["slip"].answered == 1
    assert stats.by_reason["slip"].helped == 0
    assert stats.by_reason["unreachable"].final == 1
    assert stats.time_recovering_s == pytest.approx(4 * 4.0)
    assert stats.branches["regrasp_clear"] == (1, 1)
    _write(tmp_path, records)
    text = write_report(tmp_path).read_text()
    assert "## Recovery by failure reason" in text
    assert "| missed_grasp | 1 | 1 | 1 | 4 | 0 |" in text
    assert "False successes (the robot reported success, the referee judged " in text
    assert "dining_table/mug/03" in text
    # a campaign without recoveries has no such section
    _write(tmp_path, records[3:])
    assert "Recovery by failure reason" not in write_report(tmp_path).read_text()
