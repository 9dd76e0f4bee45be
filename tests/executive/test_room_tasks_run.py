"""The room tasks end to end on the simulated HSR: fetch in the kitchen, tidy-up.

The default suite runs one fetch (``ci_scenario``); the tidy-up of three objects
(about 280 s of sim time) and a second fetch are ``slow``.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from ruamel.yaml import YAML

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


def _assert_done(record: TrialRecord) -> None:
    """The robot and the referee both call it done, the base touched nothing."""
    assert record.status == "success", record.failure
    assert record.referee.success, record.referee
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
    _assert_done(record)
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
    _assert_done(record)
    where = {body: (start, end) for body, start, end in record.referee.objects}
    assert where["noodle_box"] == ("dining_table", "counter")
    assert where["cup"] == ("dining_table", "dining_table")


@pytest.mark.slow
def test_a_soft_ball_stays_in_the_grip_on_the_way() -> None:
    # Without the room's no-slip solver the stress ball of seed 203 crept out of
    # the 10 N grip over the carry (the opening closing 49.6 -> 40.4 mm) and
    # dropped as the base turned at the counter.
    record = _run("fetch.yaml", "kitchen", "stress_ball", 203, budget_s=300.0)
    _assert_done(record)


@pytest.mark.slow
@pytest.mark.parametrize("obj", ["pringles_can", "cookies_box"])
def test_fetch_an_object_seen_in_part(obj: str) -> None:
    # Seed 211 at the dining table: the pringles can's top is out of view (0.213
    # of its 0.25 m), which read as another object until a view cut off by the
    # border counted its extents as lower bounds; the cookies box is seen 58 x 21
    # mm of its 60 x 158, and was set down with its hidden length against the
    # counter's salt box until place_on took the appearance model's extents.
    record = _run("fetch.yaml", "kitchen", obj, 211, budget_s=300.0)
    _assert_done(record)
    where = {body: (start, end) for body, start, end in record.referee.objects}
    assert where["salt_box"] == ("counter", "counter")


@pytest.mark.slow
def test_tidy_up_moves_all_three_objects() -> None:
    record = _run("tidy_table.yaml", "living_room", "mug", 1, budget_s=600.0)
    _assert_done(record)
    assert (record.referee.objects_moved, record.referee.objects_to_move) == (3, 3)
    assert {end for _, _, end in record.referee.objects} == {"side_table"}
    # The last round looked and found the table clear.
    last = record.failures_seen[-1]
    assert last.reason == "not_detected" and last.node.endswith("find_nearest")


def _tight_kitchen(folder: Path) -> Path:
    """The kitchen with the salt box to pick and the noodle box just left of it.

    The noodle box stands 10 cm nearer the robot and 13.5 cm to the left (the
    placement's free-space check allows no nearer), the cup far to the right.
    """
    yaml = YAML()
    scene = yaml.load((REPO_ROOT / "configs" / "scenes" / "kitchen.yaml").read_text())
    scene["name"] = "kitchen_tight"
    scene["objects"] = [
        {
            "object": "noodle_box",
            "on": "dining_table",
            "x_from_near_edge_m": [0.10, 0.10],
            "y_m": [0.135, 0.135],
        },
        {
            "object": "cup",
            "on": "dining_table",
            "x_from_near_edge_m": [0.2, 0.2],
            "y_m": [-0.4, -0.4],
        },
    ]
    scene["placement"]["x_from_near_edge_m"] = [0.2, 0.2]
    scene["placement"]["y_m"] = [0.0, 0.0]
    path = folder / "kitchen_tight.yaml"
    with path.open("w") as out:
        yaml.dump(scene, out)
    return path


def _pick_in(
    folder: Path, scene: Path, planner: str, *, plan_only: bool
) -> TrialRecord:
    """Drive to the dining table, find the salt box, align, plan (and pick it up)."""
    tree = folder / f"pick_{len(list(folder.iterdir()))}.yaml"
    steps = ["pregrasp", "grasp", "retreat", "object_held"]
    tree.write_text(
        "name: pick_in_kitchen\n"
        "root:\n"
        "  sequence: s\n"
        "  memory: true\n"
        "  children:\n"
        "    - skill: move_to\n"
        "      params: {place: dining_table}\n"
        "    - skill: detect\n"
        "      params: {object: salt_box, recentre: true, find_edge: true}\n"
        "    - skill: align\n"
        "    - skill: plan_grasp\n"
        f"      params: {{approaches: [sideways, sideways_tilted]{planner}}}\n"
        + ("" if plan_only else "".join(f"    - skill: {s}\n" for s in steps))
    )
    return run_trial(
        TrialRequest(task=tree, scene=str(scene), object="salt_box", seed=1)
    )


def test_the_hand_is_pre_shaped_between_neighbours(tmp_path: Path) -> None:
    scene = _tight_kitchen(tmp_path)
    # Fully open, the left finger meets the noodle box in the sweep ...
    wide = _pick_in(tmp_path, scene, ", preshape_margins_m: []", plan_only=True)
    assert wide.failure is not None and wide.failure.reason == "predicted_collision"
    assert "distal_phalanx meets the neighbour_" in wide.failure.message
    # ... opened only 2.5 or 1.5 cm wider than the box on each side, it passes,
    # the plan carries the opening, and `grasp` picks the box up with it.
    narrow = _pick_in(tmp_path, scene, "", plan_only=False)
    assert narrow.succeeded, narrow.failure
    plan = narrow.grasp_plan
    assert plan is not None
    assert 0.06 < plan["open_width_m"] < 0.11
    assert "the hand pre-shaped, opened to" in plan["ranking"][0]["message"]
    assert narrow.referee.success, narrow.referee  # held, judged by ground truth
    where = {body: end for body, _, end in narrow.referee.objects}
    assert where["noodle_box"] == "dining_table"
