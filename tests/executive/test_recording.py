"""Rerun recordings: written in sim time, read back with Rerun's reader, verified."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest
import rerun as rr
from py_trees.common import Status

from executive.errors import RecordingError
from executive.recording.blueprint import (
    CAMERA_DEPTH,
    CAMERA_OVERVIEW,
    CAMERA_RGB,
    EVENTS_FAILURES,
    EVENTS_TREE,
    PLOT_FORCES,
    PLOT_VIEWS,
    SIM_TIMELINE,
    TREE_LANES,
    TREE_STRUCTURE,
    WORLD,
    Framing,
    default_blueprint,
)
from executive.recording.columns import ColumnBuffer
from executive.recording.contacts import CONTACT_KINDS, ContactSorter
from executive.recording.model_shapes import model_shapes, shape_archetype
from executive.recording.reader import RecordingReader, verify_recording
from executive.recording.run_recording import RunRecording, entity_path
from executive.recording.tree_recorder import (
    TreeRecorder,
    lane_entities,
    status_entity,
)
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


# --------------------------------------------------------- lanes in preorder
def test_lanes_are_named_in_preorder_root_first(
    recorded: tuple[Path, RunResult],
) -> None:
    path, result = recorded
    lanes = lane_entities(result.node_paths)
    assert lanes[0] == f"{TREE_LANES}/0_task"
    assert lanes[1] == f"{TREE_LANES}/1_task.retry"
    # The viewer sorts lanes by name: the names keep the tree's preorder.
    assert sorted(lanes) == list(lanes)
    reader = RecordingReader(path)
    assert set(lanes) <= set(reader.entity_paths)
    # Each lane holds the same states as the lane by node path.
    for node, lane in zip(result.node_paths, lanes, strict=True):
        assert reader.states(lane) == reader.states(status_entity(node))


def test_lane_names_are_zero_padded_and_escaped() -> None:
    paths = ["root", *(f"root/n{i}" for i in range(10)), "root/a b#2"]
    lanes = lane_entities(paths)
    assert lanes[0] == f"{TREE_LANES}/00_root"
    assert lanes[10] == f"{TREE_LANES}/10_root.n9"
    assert lanes[11] == f"{TREE_LANES}/11_root.a\\ b\\#2"
    assert sorted(lanes) == list(lanes)


def test_blueprint_lists_lanes_frames_the_workspace_and_splits_plots(
    tmp_path: Path,
) -> None:
    lanes = lane_entities(["r", "r/a", "r/a/b"])
    framing = Framing(eye_m=(0.3, 1.9, 1.7), target_m=(0.6, 0.0, 0.6))
    path = tmp_path / "bp.rrd"
    with RunRecording(
        path,
        recording_id="bp",
        blueprint=default_blueprint(lanes=lanes, framing=framing),
    ) as rec:
        rec.set_time(0.0)
        rec.scalar(f"{PLOT_FORCES}/environment", 1.0)
    views = RecordingReader(path).views()
    (tree,) = [v for v in views if v.kind == "StateTimeline"]
    assert tree.origin == TREE_LANES
    assert tree.contents == tuple(f"+ {lane}" for lane in lanes)
    (world,) = [v for v in views if v.kind == "3D"]
    assert world.origin == WORLD
    assert world.properties["EyeControls3D:look_target"] == [
        pytest.approx([0.6, 0.0, 0.6])
    ]
    assert world.properties["EyeControls3D:position"] == [
        pytest.approx([0.3, 1.9, 1.7])
    ]
    plots = {v.origin: v.name for v in views if v.kind == "TimeSeries"}
    assert plots == dict(PLOT_VIEWS)
    assert all("[" in name for name in plots.values()), "units in every plot name"
    assert {v.origin for v in views if v.kind == "2D"} == {
        CAMERA_RGB,
        CAMERA_DEPTH,
        CAMERA_OVERVIEW,
    }


# ---------------------------------------------------------- columns, hooks
def test_column_buffer_writes_rows_as_columns(tmp_path: Path) -> None:
    path = tmp_path / "cols.rrd"
    with RunRecording(path, recording_id="cols") as rec:
        buffer = ColumnBuffer(rec, max_rows=3)
        for k in range(5):
            t = 0.01 * k
            buffer.add("plots/xy", t, rr.Scalars.columns, scalars=[k, -k])
            buffer.add(
                "world/frame",
                t,
                rr.Transform3D.columns,
                translation=[[k, 0.0, 0.0]],
                quaternion=[[0.0, 0.0, 0.0, 1.0]],
            )
            points = np.zeros((k % 2 * 2, 3)) + k  # 0 or 2 points a row
            buffer.add(
                "world/contacts/x",
                t,
                rr.Arrows3D.columns,
                vectors=points,
                origins=points,
                labels=[f"c{k}"] * len(points),
            )
        buffer.flush()
    reader = RecordingReader(path)
    times, values = reader.scalar_rows("plots/xy")
    assert times == pytest.approx([0.0, 0.01, 0.02, 0.03, 0.04])
    assert values.tolist() == [[k, -k] for k in range(5)]
    _, translations, quaternions = reader.transforms("world/frame")
    assert translations[:, 0].tolist() == [0, 1, 2, 3, 4]
    assert quaternions[:, 3].tolist() == [1.0] * 5
    arrows = reader.arrows("world/contacts/x")
    assert [len(v) for _, _, v in arrows] == [0, 2, 0, 2, 0]
    assert arrows[1][1] == pytest.approx(np.ones((2, 3)))
    verify_recording(path)


def test_column_buffer_rejects_ragged_rows(tmp_path: Path) -> None:
    with RunRecording(tmp_path / "r.rrd", recording_id="r") as rec:
        buffer = ColumnBuffer(rec)
        with pytest.raises(ValueError, match="differ in length"):
            buffer.add(
                "world/x",
                0.0,
                rr.Arrows3D.columns,
                vectors=np.zeros((2, 3)),
                origins=np.zeros((1, 3)),
            )
        with pytest.raises(ValueError, match="max_rows"):
            ColumnBuffer(rec, max_rows=0)


def test_close_hooks_run_once_before_the_file_closes(tmp_path: Path) -> None:
    path = tmp_path / "hooks.rrd"
    rec = RunRecording(path, recording_id="hooks")
    calls: list[str] = []

    def last_words() -> None:
        calls.append("hook")
        rec.set_time(1.0)
        rec.text("events/last", "written by a close hook")

    rec.add_close_hook(last_words)
    rec.close()
    rec.close()
    assert calls == ["hook"]
    assert RecordingReader(path).texts("events/last")[0].sim_time_s == 1.0


# ------------------------------------------------------- model shapes, contacts
ALL_GEOMS = """
<mujoco>
  <asset>
    <mesh name="tetra" vertex="0 0 0  0.1 0 0  0 0.1 0  0 0 0.1"/>
  </asset>
  <worldbody>
    <geom name="ground" type="plane" size="0 0 0.1" rgba="0.5 0.5 0.5 1"/>
    <body name="robot" pos="0 0 1">
      <freejoint/>
      <geom name="b" type="box" size="0.1 0.2 0.3" rgba="1 0 0 1"/>
      <geom name="s" type="sphere" size="0.05" pos="0 0 0.4"/>
      <geom name="e" type="ellipsoid" size="0.1 0.05 0.02" pos="0.3 0 0"/>
      <geom name="c" type="cylinder" size="0.04 0.1" pos="-0.3 0 0"/>
      <geom name="k" type="capsule" size="0.03 0.2" pos="0 0.4 0" euler="90 0 0"/>
      <geom name="m" type="mesh" mesh="tetra" pos="0 -0.4 0"/>
      <geom name="hidden" type="box" size="0.1 0.1 0.1" group="3"/>
      <geom name="glass" type="box" size="0.1 0.1 0.01" rgba="1 1 1 0" pos="0 0 -0.4"/>
    </body>
  </worldbody>
</mujoco>
"""


def test_every_drawn_geom_becomes_its_shape(tmp_path: Path) -> None:
    model = mujoco.MjModel.from_xml_string(ALL_GEOMS)
    shapes = {s.name: s for s in model_shapes(model)}
    assert set(shapes) == {"ground", "b", "s", "e", "c", "k", "m", "glass"}
    assert shapes["b"].body == "robot" and shapes["ground"].body == "world"
    assert shapes["b"].rgba.tolist() == [255, 0, 0, 255]
    assert shapes["glass"].see_through and shapes["glass"].rgba[3] > 0
    assert len(shapes["m"].vertices_m) == 4 and len(shapes["m"].triangles) == 4
    kinds = {
        "ground": "Boxes3D",
        "b": "Boxes3D",
        "s": "Ellipsoids3D",
        "e": "Ellipsoids3D",
        "c": "Cylinders3D",
        "k": "Capsules3D",
        "m": "Mesh3D",
        "glass": "Boxes3D",
    }
    path = tmp_path / "shapes.rrd"
    with RunRecording(path, recording_id="shapes") as rec:
        for shape in shapes.values():
            rec.stream.log(f"shapes/{shape.name}", shape_archetype(shape), static=True)
    reader = RecordingReader(path)
    for name, archetype in kinds.items():
        assert reader.archetypes(f"shapes/{name}", static=True) == (archetype,)
    verify_recording(path)


CONTACT_SCENE = """
<mujoco>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <body name="robot" pos="0 0 0.1">
      <freejoint/>
      <geom name="robot_foot" type="box" size="0.1 0.1 0.1" mass="1"/>
      <body name="robot_arm" pos="0 0 0.2">
        <joint type="hinge" axis="0 1 0"/>
        <geom name="robot_hand" type="box" size="0.05 0.05 0.05" mass="0.1"/>
      </body>
    </body>
    <body name="box" pos="0.5 0 0.05">
      <freejoint/>
      <geom name="box_geom" type="box" size="0.05 0.05 0.05" mass="0.2"/>
    </body>
  </worldbody>
</mujoco>
"""


def test_contacts_are_sorted_by_kind_with_forces_on_our_side() -> None:
    model = mujoco.MjModel.from_xml_string(CONTACT_SCENE)
    data = mujoco.MjData(model)
    for _ in range(200):
        mujoco.mj_step(model, data)
    robot = frozenset({model.body("robot").id, model.body("robot_arm").id})
    sorter = ContactSorter(
        model, robot_bodies=robot, object_bodies=frozenset({model.body("box").id})
    )
    assert sorter.touches_environment(data)
    found = sorter.contacts(data)
    assert set(found) == set(CONTACT_KINDS)
    feet, boxes = found["robot_environment"], found["object_environment"]
    assert len(feet.labels) >= 1 and len(boxes.labels) >= 1
    assert not found["robot_object"].labels
    # The floor carries the robot (1.1 kg) and the box (0.2 kg): the forces on them
    # point up and add up to their weights.
    g = 9.81
    assert feet.forces_N[:, 2].sum() == pytest.approx(1.1 * g, rel=0.02)
    assert boxes.forces_N[:, 2].sum() == pytest.approx(0.2 * g, rel=0.02)
    assert feet.labels[0].startswith("robot_foot | floor: ")
    assert np.all(np.abs(feet.positions_m[:, 2]) < 1e-3)
