"""The room tasks end to end on the simulated HSR: fetch in the kitchen, tidy-up.

The default suite runs one fetch (``ci_scenario``); the tidy-up of three objects
(about 280 s of sim time) and a second fetch are ``slow``.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from common import REPO_ROOT
from executive.recording.reader import RecordingReader
from executive.trial import TrialRequest, run_trial
from executive.trial.record import TrialRecord

TASKS = REPO_ROOT / "configs" / "tasks"


def _run(
    task: str,
    scene: str,
    obj: str,
    seed: int,
    *,
    budget_s: float,
    rrd: Path | None = None,
) -> TrialRecord:
    return run_trial(
        TrialRequest(
            task=TASKS / task,
            scene=scene,
            object=obj,
            seed=seed,
            budget_s=budget_s,
            rrd=rrd,
        )
    )


def _assert_room_record(record: TrialRecord) -> None:
    verdict = record.referee
    assert verdict.navigation_collisions == 0, verdict
    assert verdict.max_base_contact_N == 0.0
    assert record.base_travel_m > 2.0  # it drove between the furniture
    # JSON-able, and read back to the same record.
    assert TrialRecord.from_json(json.loads(json.dumps(record.to_json()))) == record


@pytest.mark.slow
@pytest.mark.ci_scenario
def test_fetch_brings_the_mug_to_the_counter(tmp_path: Path) -> None:
    rrd = tmp_path / "fetch.rrd"
    record = _run("fetch.yaml", "kitchen", "mug", 1, budget_s=300.0, rrd=rrd)
    assert record.status == "success", record.failure
    assert record.referee.success, record.referee
    _assert_room_record(record)
    where = {body: (start, end) for body, start, end in record.referee.objects}
    assert where["mug"] == ("dining_table", "counter")
    # The clutter stays where it stood.
    assert where["cup"] == ("dining_table", "dining_table")
    assert where["noodle_box"] == ("dining_table", "dining_table")
    assert where["salt_box"] == ("counter", "counter")
    assert record.args == ()  # the tree's `object` came from the trial
    # The recording shows the room, the paths driven and what the laser saw.
    reader = RecordingReader(rrd)
    paths = reader.entity_paths
    assert any("furniture_counter" in p for p in paths)
    drives = reader.rows("world/navigation/path", "LineStrips3D:strips")
    assert len(drives) >= 2  # to the table, to the counter
    laser = reader.points("world/navigation/laser")
    assert laser and len(laser[0][1]) > 100
    # Recording only reads: the same trial unrecorded computes the same.
    plain = _run("fetch.yaml", "kitchen", "mug", 1, budget_s=300.0)
    assert plain.comparable() | {"rrd": None} == record.comparable() | {"rrd": None}


@pytest.mark.slow
def test_fetch_finds_the_named_object_among_others() -> None:
    # The kitchen's clutter is the cup and the noodle box; as the trial's object
    # the noodle box replaces its entry, so the cup stands beside it.
    record = _run("fetch.yaml", "kitchen", "noodle_box", 2, budget_s=300.0)
    assert record.status == "success", record.failure
    assert record.referee.success, record.referee
    _assert_room_record(record)
    where = {body: (start, end) for body, start, end in record.referee.objects}
    assert where["noodle_box"] == ("dining_table", "counter")
    assert where["cup"] == ("dining_table", "dining_table")


@pytest.mark.slow
def test_tidy_up_moves_all_three_objects() -> None:
    record = _run("tidy_table.yaml", "living_room", "mug", 1, budget_s=600.0)
    assert record.status == "success", record.failure
    assert record.referee.success, record.referee
    _assert_room_record(record)
    assert (record.referee.objects_moved, record.referee.objects_to_move) == (3, 3)
    assert {end for _, _, end in record.referee.objects} == {"side_table"}
    # The last round looked and found the table clear.
    last = record.failures_seen[-1]
    assert last.reason == "not_detected" and last.node.endswith("find_nearest")
