"""Rerun recordings: written in sim time, read back with Rerun's reader, verified."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from py_trees.common import Status

from executive.errors import RecordingError
from executive.recording.blueprint import (
    CAMERA_DEPTH,
    CAMERA_RGB,
    EVENTS_FAILURES,
    EVENTS_TREE,
    SIM_TIMELINE,
    TREE_STRUCTURE,
)
from executive.recording.reader import RecordingReader, verify_recording
from executive.recording.run_recording import RunRecording, entity_path
from executive.recording.tree_recorder import TreeRecorder, status_entity
from executive.runner import RunResult
from tests.executive.helpers import run_tree, write_tree

TREE = """
name: t
root:
  sequence: task
  memory: true
  children:
    - retry: {attempts: 2}
      child:
        skill: scripted
        name: grasp
        params: {script: [failure, running, success]}
    - {skill: wait, name: settle, params: {duration_s: 0.2}}
    - {skill: scripted, name: settle}
"""


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, RunResult]:
    folder = tmp_path_factory.mktemp("rrd")
    path = folder / "run.rrd"
    with RunRecording(path, recording_id="test-run") as recording:
        result = run_tree(write_tree(folder, TREE), observers=[TreeRecorder(recording)])
    return path, result


def test_tree_entities_read_back(recorded: tuple[Path, RunResult]) -> None:
    path, _ = recorded
    reader = RecordingReader(path)
    assert reader.application_id == "lucy"
    assert reader.recording_id == "test-run"
    assert reader.has_blueprint
    assert SIM_TIMELINE in reader.timelines()
    lanes = {
        status_entity(p)
        for p in (
            "task",
            "task/retry",
            "task/retry/grasp",
            "task/settle",
            "task/settle#2",
        )
    }
    expected = lanes | {TREE_STRUCTURE, f"{TREE_STRUCTURE}/result", EVENTS_TREE}
    expected.add(EVENTS_FAILURES)
    assert expected <= set(reader.entity_paths)
    assert reader.archetypes(status_entity("task/retry/grasp")) == (
        "StateChange",
        "StateConfiguration",
    )


def test_node_states_follow_the_history(recorded: tuple[Path, RunResult]) -> None:
    path, result = recorded
    reader = RecordingReader(path)
    # grasp: F at t 0.0 (retry R), R at 0.1, S at 0.2
    states = reader.states(status_entity("task/retry/grasp"))
    assert [s for _, s in states] == ["FAILURE", "RUNNING", "SUCCESS"]
    assert [t for t, _ in states] == pytest.approx([0.0, 0.1, 0.2])
    # the escaped sibling name round-trips
    assert reader.states(status_entity("task/settle#2"))[-1][1] == "SUCCESS"
    assert result.status == Status.SUCCESS


def test_failures_and_result_are_text_events(recorded: tuple[Path, RunResult]) -> None:
    path, _ = recorded
    reader = RecordingReader(path)
    rows = reader.texts(EVENTS_FAILURES)
    assert rows[0].level == "WARN"
    assert rows[0].text.startswith("missed_grasp at task/retry/grasp: scripted failure")
    assert rows[0].sim_time_s == pytest.approx(0.0)
    assert rows[-1].level == "INFO"
    assert rows[-1].text.startswith("run SUCCESS after")
    transitions = [r.text for r in reader.texts(EVENTS_TREE)]
    assert "task/retry/grasp: FAILURE -> RUNNING" in transitions
    (tree,) = reader.texts(TREE_STRUCTURE)
    assert tree.sim_time_s is None  # static
    assert "grasp" in tree.text and "Tick rate 10 Hz" in tree.text


def test_rerun_rrd_verify_passes(recorded: tuple[Path, RunResult]) -> None:
    path, _ = recorded
    assert "verified" in verify_recording(path)


def test_rerun_rrd_verify_rejects_a_corrupt_file(tmp_path: Path) -> None:
    bad = tmp_path / "bad.rrd"
    bad.write_bytes(b"RRF2" + bytes(range(256)) * 4)
    with pytest.raises(RecordingError, match="verify failed"):
        verify_recording(bad)
    with pytest.raises(RecordingError):
        RecordingReader(bad)
    with pytest.raises(RecordingError, match="no recording"):
        RecordingReader(tmp_path / "missing.rrd")


def test_generic_helpers_round_trip(tmp_path: Path) -> None:
    path = tmp_path / "helpers.rrd"
    rng = np.random.default_rng(0)
    cloud = rng.random((50, 3))
    with RunRecording(path, recording_id="helpers") as rec:
        for k in range(3):
            rec.set_time(0.5 * k)
            rec.scalar("plots/m_cap", 0.25 * k)
        rec.points3d("world/object/cloud", cloud, colors=[255, 0, 0], radii_m=0.002)
        rec.path3d("world/hand/planned", cloud[:10], color=[0, 255, 0])
        rec.image(CAMERA_RGB, np.zeros((4, 6, 3), dtype=np.uint8))
        rec.depth(CAMERA_DEPTH, np.full((4, 6), 0.8))
        rec.text("events/detect", "found noodles", level="INFO")
        rec.document("notes", "# hello")
    reader = RecordingReader(path)
    times, values = reader.scalars("plots/m_cap")
    assert times == pytest.approx([0.0, 0.5, 1.0])
    assert values == pytest.approx([0.0, 0.25, 0.5])
    assert reader.archetypes("world/object/cloud") == ("Points3D",)
    assert reader.archetypes("world/hand/planned") == ("LineStrips3D",)
    assert reader.archetypes(CAMERA_RGB) == ("Image",)
    assert reader.archetypes(CAMERA_DEPTH) == ("DepthImage",)
    assert reader.texts("events/detect")[0].text == "found noodles"
    assert reader.texts("notes")[0].text == "# hello"
    with pytest.raises(RecordingError, match="entities: camera/depth"):
        reader.scalars("plots/sigma_min")
    verify_recording(path)


def test_helpers_check_shapes_and_closing(tmp_path: Path) -> None:
    rec = RunRecording(tmp_path / "x.rrd", recording_id="x")
    with pytest.raises(RecordingError, match=r"\(n, 3\)"):
        rec.points3d("world/p", np.zeros((4, 2)))
    with pytest.raises(RecordingError, match=r"\(h, w, 3\)"):
        rec.image(CAMERA_RGB, np.zeros((4, 4)))
    with pytest.raises(RecordingError, match=r"\(h, w\)"):
        rec.depth(CAMERA_DEPTH, np.zeros((4, 4, 1)))
    rec.close()
    with pytest.raises(RecordingError, match="closed"):
        rec.scalar("plots/a", 1.0)


def test_entity_path_escapes_each_part() -> None:
    assert entity_path("tree", "a b", "c#2") == "tree/a\\ b/c\\#2"
