"""configs/tasks/grasp.yaml end to end on the simulated HSR, with fault injection.

The default suite runs one trial per table (marked ``ci_scenario``) plus the fault
cases; the slow set runs every object on both tables. Each trial is judged by the
referee, and the robot's own verdict must agree with it.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from common import REPO_ROOT
from executive.recording.reader import RecordingReader, verify_recording
from executive.trial import Faults, TrialRecord, TrialRequest, run_trial
from executive.trial.judge import outcome_class

GRASP = REPO_ROOT / "configs" / "tasks" / "grasp.yaml"
OBJECTS = (
    "noodle_box",
    "salt_box",
    "light_ball",
    "duct_tape",
    "coffee_cup",
    "cup",
    "mug",
    "toy",
    "e_stop",
    "sponge",
    "bowl",
    "stress_ball",
    "cookies_box",
    "shampoo_bottle",
    "pringles_can",
)
#: Placements where the baseline grasp is known to succeed (the CI cases).
CI_CASES = (("dining_table", "noodle_box", 1), ("coffee_table", "mug", 0))


def _trial(scene: str, obj: str, seed: int, **kwargs: object) -> TrialRecord:
    return run_trial(
        TrialRequest(task=GRASP, scene=scene, object=obj, seed=seed, **kwargs)
    )


def _assert_record_shape(record: TrialRecord) -> None:
    data = record.to_json()
    for key in (
        "status",
        "failure",
        "referee",
        "task",
        "scene",
        "object",
        "seed",
        "sim_time_s",
        "wall_time_s",
        "base_travel_m",
    ):
        assert key in data, key
    assert set(data["referee"]) >= {"success", "reason"}
    # JSON-able, and read back to the same record.
    assert TrialRecord.from_json(json.loads(json.dumps(data))) == record


@pytest.mark.slow
@pytest.mark.ci_scenario
@pytest.mark.parametrize(("scene", "obj", "seed"), CI_CASES)
def test_grasp_succeeds_and_the_referee_agrees(scene: str, obj: str, seed: int) -> None:
    record = _trial(scene, obj, seed)
    _assert_record_shape(record)
    assert record.status == "success", record.failure
    assert record.referee.success, record.referee
    assert record.failure is None
    assert 5.0 < record.sim_time_s < 60.0
    assert record.paths.executed, "the motion trace is empty"
    # Planned and executed differ, within tolerance (the paper's Fig. 6).
    assert record.paths.max_deviation_m < 0.05


@pytest.mark.slow
@pytest.mark.parametrize("scene", ("dining_table", "coffee_table"))
@pytest.mark.parametrize("obj", OBJECTS)
def test_every_object_runs_and_failures_are_explained(scene: str, obj: str) -> None:
    record = _trial(scene, obj, 1)
    _assert_record_shape(record)
    if record.status == "failure":
        assert record.failure is not None
        assert record.failure.reason != "unspecified"
        assert record.failure.message
    if not record.referee.success:
        assert record.referee.reason is not None


#: A real touch of the furniture, by the referee's contact forces [N].
TOUCH_N = 5.0


def test_glass_shelf_under_the_path_is_a_collision() -> None:
    # The hand meets the invisible shelf; the wrist sensor stops the approach
    # before the contact becomes a strong collision.
    record = _trial("dining_table_glass_shelf", "noodle_box", 0)
    assert record.failure.reason == "collision", record.failure
    assert "wrist force" in record.failure.message
    assert TOUCH_N < record.referee.max_table_force_N
    assert not record.referee.success


def test_offset_pose_estimate_is_a_missed_grasp() -> None:
    record = _trial(
        "dining_table", "noodle_box", 0, faults=Faults(pose_offset_m=(0.0, 0.12, 0.0))
    )
    assert record.failure.reason == "missed_grasp", record.failure
    assert outcome_class(record.failure.reason) == record.referee.reason


def test_low_pose_estimate_hits_the_table() -> None:
    record = _trial(
        "dining_table", "noodle_box", 0, faults=Faults(pose_offset_m=(0.0, 0.0, -0.05))
    )
    assert record.failure.reason == "collision", record.failure
    assert TOUCH_N < record.referee.max_table_force_N
    assert not record.referee.success


def test_empty_table_is_not_detected() -> None:
    record = _trial("dining_table", "noodle_box", 0, faults=Faults(empty_table=True))
    assert record.failure.reason == "not_detected", record.failure
    assert "find" in record.failure.node
    assert record.referee.reason == "not_grasped"
    assert record.base_travel_m < 0.01


EXPECTED_ENTITIES = (
    "tree/status/pick_up/grasp",
    "plots/joints/arm_lift_joint",
    "plots/wholebody/m_cap",
    "plots/wholebody/sigma_min",
    "plots/hand/planned/x",
    "plots/hand/executed/z",
    "world/hand/planned",
    "world/hand/executed",
    "world/base/path",
    "camera/rgb",
    "camera/depth",
    "world/object/points",
    "world/object/estimate",
    "world/object/true",
    "events/failures",
)


@pytest.mark.slow
@pytest.mark.ci_scenario
def test_lucy_run_writes_json_rrd_and_picture(tmp_path: Path) -> None:
    out = tmp_path / "r.json"
    rrd = tmp_path / "r.rrd"
    png = tmp_path / "r.png"
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "executive.cli",
            "run",
            str(GRASP),
            "--scene",
            "dining_table",
            "--object",
            "noodle_box",
            "--seed",
            "1",
            "--json",
            str(out),
            "--rrd",
            str(rrd),
            "--png",
            str(png),
        ],
        capture_output=True,
        text=True,
        check=False,
        cwd=REPO_ROOT,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    _assert_record_shape(TrialRecord.from_json(json.loads(out.read_text())))
    assert png.stat().st_size > 10_000
    verify_recording(rrd)
    entities = set(RecordingReader(rrd).entity_paths)
    missing = [
        e for e in EXPECTED_ENTITIES if not any(p.startswith(e) for p in entities)
    ]
    assert not missing, f"missing {missing}; have {sorted(entities)[:40]}"


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (
            ["run", "nope.yaml", "--scene", "dining_table", "--object", "mug"],
            "not found",
        ),
        (["run", str(GRASP), "--scene", "attic", "--object", "mug"], "attic"),
        (["run", str(GRASP), "--scene", "dining_table", "--object", "vase"], "vase"),
        (
            [
                "run",
                str(GRASP),
                "--scene",
                "dining_table",
                "--object",
                "mug",
                "--arg",
                "x",
            ],
            "NAME=VALUE",
        ),
    ],
)
def test_bad_input_exits_2_with_one_line(argv: list[str], needle: str) -> None:
    result = subprocess.run(
        [sys.executable, "-m", "executive.cli", *argv],
        capture_output=True,
        text=True,
        check=False,
        cwd=REPO_ROOT,
    )
    assert result.returncode == 2, result.stderr
    assert needle in result.stderr
    assert "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
