"""The console around a trial: verdicts, replay, video, MJCF, tree details, skills."""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path

import imageio.v2 as imageio
import mujoco
import pydot
import pytest

from common import REPO_ROOT, configs_dir
from executive.cli import main
from executive.commands.trial_output import exit_code, print_summary
from executive.trial import TrialRecord, TrialRequest
from skills.failure import Failure, FailureReason
from tests.executive.campaign_fns import stand_in_record

GRASP = REPO_ROOT / "configs" / "tasks" / "grasp.yaml"


def _args(**flags: object) -> argparse.Namespace:
    defaults = {"rrd": None, "json": None, "png": None, "mp4": None}
    return argparse.Namespace(**{**defaults, "exit_from": "referee", **flags})


def _disagreeing() -> TrialRecord:
    """The robot reported success; the referee saw the object slip out."""
    request = TrialRequest(task=GRASP, scene="dining_table", object="light_ball")
    record = stand_in_record(request, success=True)
    return dataclasses.replace(
        record,
        referee=dataclasses.replace(record.referee, success=False, reason="slip"),
    )


def test_a_disagreement_is_one_line_and_the_exit_code_follows_the_choice(
    capsys: pytest.CaptureFixture[str],
) -> None:
    record = _disagreeing()
    print_summary(record, _args(), {})
    out = capsys.readouterr().out
    lines = [line for line in out.splitlines() if "DISAGREE" in line]
    assert len(lines) == 1
    assert "robot reported success" in lines[0] and "failure (slip)" in lines[0]
    assert exit_code(record, "referee") == 1
    assert exit_code(record, "robot") == 0


def test_no_disagreement_line_when_they_agree(
    capsys: pytest.CaptureFixture[str],
) -> None:
    request = TrialRequest(task=GRASP, scene="dining_table", object="mug")
    record = stand_in_record(request, success=False)
    record = dataclasses.replace(
        record,
        failure=Failure(
            reason=FailureReason.SLIP, node="g", sim_time_s=1.0, message="slip"
        ),
    )
    print_summary(record, _args(), {})
    assert "DISAGREE" not in capsys.readouterr().out
    assert exit_code(record, "referee") == exit_code(record, "robot") == 1


def test_view_writes_mjcf_that_plain_mujoco_loads(tmp_path: Path) -> None:
    out = tmp_path / "scene.xml"
    assert (
        main(
            [
                "view",
                "--scene",
                "coffee_table",
                "--object",
                "cup",
                "--seed",
                "2",
                "--mjcf",
                str(out),
            ]
        )
        == 0
    )
    model = mujoco.MjModel.from_xml_path(str(out))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("trial_start").id)
    mujoco.mj_forward(model, data)
    cup = data.body("cup").xpos
    # The keyframe holds the reset: the cup stands on the coffee table (0.42 m).
    assert 0.40 < cup[2] < 0.50
    assert not (tmp_path / "scene.png").exists()  # only what was asked for


def test_view_interactive_without_a_display_is_one_clear_line(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["view", "--interactive"]) == 2
    err = capsys.readouterr().err
    assert "needs a display" in err and len(err.strip().splitlines()) == 1


def test_tree_detail_and_dot(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    dot = tmp_path / "grasp.dot"
    assert main(["tree", str(GRASP), "--detail", "--dot", str(dot)]) == 0
    out = capsys.readouterr().out
    assert "success: held" in out
    assert (
        "grasp [skill grasp; reads target<-target_pose, plan<-grasp_plan (if written); "
        "writes width->grasp_width" in out
    )
    assert "approach_speed_mps=0.06" in out
    assert "retry [retry: attempts=5]" in out
    (graph,) = pydot.graph_from_dot_file(str(dot))
    names = {n.get_name().strip('"') for n in graph.get_nodes()}
    assert {"pick_up", "grasp", "retreat"} <= names


def test_skills_lists_parameters_with_types_defaults_and_units(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["skills"]) == 0
    out = capsys.readouterr().out
    for name in ("detect", "align", "pregrasp", "grasp", "retreat", "place"):
        assert f"\n{name}: " in f"\n{out}"
    assert "  reach_high_m [m]: float = 0.6" in out
    assert "  timeout_s [s]: float = 30.0" in out
    assert "  writes: target (target_pose)" in out


def test_a_users_library_must_load(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    library = tmp_path / "library.yaml"
    library.write_text("schema_version: 1\nprimitives: {}\nskills: {grasp: []}\n")
    code = main(
        [
            "run",
            str(GRASP),
            "--scene",
            "dining_table",
            "--object",
            "mug",
            "--library",
            str(library),
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and "library.yaml" in err


@pytest.mark.slow
def test_run_with_a_users_own_library(tmp_path: Path) -> None:
    # The user's library: the coffee-table primitive for every surface (copied
    # files, nothing tracked edited); the record names it.
    shipped = configs_dir() / "primitives"
    for name in ("sideways_grasp_coffee.yaml", "sideways_grasp_dining.yaml"):
        (tmp_path / name).write_text((shipped / name).read_text())
    library = tmp_path / "mine.yaml"
    library.write_text(
        "schema_version: 1\nprimitives:\n  only: {file: sideways_grasp_coffee.yaml}\n"
        "skills:\n  grasp:\n    - {primitive: only}\n"
        "  place:\n    - {primitive: only}\n"
    )
    out = tmp_path / "r.json"
    code = main(
        [
            "run",
            str(GRASP),
            "--scene",
            "coffee_table",
            "--object",
            "mug",
            "--seed",
            "0",
            "--library",
            str(library),
            "--json",
            str(out),
            "--no-progress",
        ]
    )
    record = TrialRecord.from_json(json.loads(out.read_text()))
    assert code in (0, 1)
    assert record.library is not None and record.library.endswith("mine.yaml")


@pytest.mark.slow
@pytest.mark.ci_scenario
def test_replay_of_a_campaign_trial_is_identical_and_the_video_plays(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    campaign = tmp_path / "c.yaml"
    campaign.write_text(
        "name: small\ntask: tasks/grasp.yaml\nscenes: [dining_table]\n"
        "objects: [noodle_box]\nseeds: [1, 2]\nmax_sim_time_s: 60\n"
    )
    out = tmp_path / "out"
    assert main(
        [
            "campaign",
            str(campaign),
            "--out",
            str(out),
            "--rrd",
            "none",
            "--workers",
            "1",
            "--no-progress",
        ]
    ) in (0, 1)
    capsys.readouterr()
    report = (out / "report.md").read_text()
    video = tmp_path / "replay.mp4"
    for trial in ("dining_table/noodle_box/00", "dining_table/noodle_box/01"):
        code = main(
            [
                "replay",
                str(out),
                trial,
                "--no-progress",
                *(("--mp4", str(video)) if trial.endswith("01") else ()),
            ]
        )
        text = capsys.readouterr().out
        assert code == 0, text
        assert f"the record of {trial} is reproduced exactly" in text
    # The failed trial is listed with its replay command.
    assert f"lucy replay {out} dining_table/noodle_box/01" in report
    # A standard reader sees an H.264 stream of 640 x 480 frames: one per tick,
    # then the verdict held for a second and a half.
    reader = imageio.get_reader(str(video))
    meta = reader.get_meta_data()
    assert meta["codec"] == "h264" and meta["size"] == (640, 480)
    frames = sum(1 for _ in reader)
    record = TrialRecord.from_json(
        json.loads((out / "trials.jsonl").read_text().splitlines()[1])
    )
    assert frames == record.ticks + 1 + 15


def test_replay_names_the_trials_it_has(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    request = TrialRequest(
        task=GRASP, scene="dining_table", object="mug", trial_id="dining_table/mug/00"
    )
    (tmp_path / "trials.jsonl").write_text(
        json.dumps(stand_in_record(request, success=True).to_json()) + "\n"
    )
    assert main(["replay", str(tmp_path), "dining_table/mug/01"]) == 2
    err = capsys.readouterr().err
    assert "no trial 'dining_table/mug/01'" in err and "dining_table/mug/00" in err


SHORT_DEMO = """name: t
scene: dining_table
object: noodle_box
object_placement: {x_from_near_edge_m: 0.12}
look_at_m: [0.45, 0.0, 0.85]
board_in_grasp: {xyz_m: [0.0, 0.0, 0.12], rpy_deg: [70.0, 0.0, -90.0]}
path:
  - {t_s: 0.0, xyz_m: [0.30, 0.0, 0.84]}
  - {t_s: 1.0, xyz_m: [0.40, 0.0, 0.82]}
"""


def test_demo_record_shows_progress(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = tmp_path / "d.yaml"
    spec.write_text(SHORT_DEMO)
    assert main(["demo", "record", str(spec), "--out", str(tmp_path / "d.csv")]) == 0
    err = capsys.readouterr().err
    assert "recording" in err and "31/31" in err  # 1 s at 30 Hz: 31 frames
    assert (
        main(
            [
                "demo",
                "record",
                str(spec),
                "--out",
                str(tmp_path / "e.csv"),
                "--no-progress",
            ]
        )
        == 0
    )
    assert "recording" not in capsys.readouterr().err


def test_a_record_from_another_commit_replays_with_a_warning(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from executive.trial.record import Provenance

    request = TrialRequest(
        task=GRASP, scene="dining_table", object="mug", trial_id="dining_table/mug/00"
    )
    record = dataclasses.replace(
        stand_in_record(request, success=True),
        provenance=Provenance(lucy_version="0.0.9", commit="abc123"),
    )
    (tmp_path / "trials.jsonl").write_text(json.dumps(record.to_json()) + "\n")
    code = main(["replay", str(tmp_path), "dining_table/mug/00", "--no-progress"])
    captured = capsys.readouterr()
    assert "written by lucy 0.0.9 at commit abc123" in captured.err
    # The stand-in record was not a real run: the replay says it differs.
    assert code == 1 and "DIFFERS" in captured.out
