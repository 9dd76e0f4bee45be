"""A real trial's recording shows the world: read back what a failed trial recorded.

One collision trial (grasp.yaml, dining table, noodle box, seed 0: the arm hits
the table top and the safety stop, from the robot's own senses, ends the grasp) is
recorded once per module and read back with Rerun's own reader; the same request
unrecorded must give the same record. The slow set adds a successful grasp (seed 1)
and the screenshot script.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from common import REPO_ROOT
from executive.recording.blueprint import (
    CAMERA_DEPTH,
    CAMERA_OVERVIEW,
    CAMERA_RGB,
    OBJECT_TRUE,
    PLOT_VIEWS,
    TREE_LANES,
    WORLD_BODIES,
    WORLD_CONTACTS,
)
from executive.recording.model_shapes import model_shapes
from executive.recording.reader import RecordingReader, verify_recording
from executive.recording.scene_recorder import CONTACT_ARROW_M_PER_N, body_entity
from executive.recording.sensing_recorder import SENSING_SERIES
from executive.recording.tree_recorder import lane_entities
from executive.runner import preorder
from executive.trees.builder import build_tree
from executive.trees.registry import default_registry
from executive.trial import TrialRecord, TrialRequest, run_trial
from executive.trial.rig import cached_rig
from executive.trial.run import load_trial_tree
from skills.failure import node_path

GRASP = REPO_ROOT / "configs" / "tasks" / "grasp.yaml"
SCENE, OBJECT = "dining_table", "noodle_box"
COLLISION_SEED, SUCCESS_SEED = 0, 1
#: The trial's hold check runs this long after the tree [s] (the judge's default).
HOLD_S = 2.0


def _request(seed: int, rrd: Path | None = None) -> TrialRequest:
    return TrialRequest(task=GRASP, scene=SCENE, object=OBJECT, seed=seed, rrd=rrd)


@pytest.fixture(scope="module")
def collision(
    tmp_path_factory: pytest.TempPathFactory,
) -> tuple[TrialRecord, RecordingReader]:
    rrd = tmp_path_factory.mktemp("world_rrd") / "collision.rrd"
    record = run_trial(_request(COLLISION_SEED, rrd))
    assert record.failure is not None and record.failure.reason.value == "collision"
    return record, RecordingReader(rrd)


pytestmark = pytest.mark.slow


@pytest.mark.ci_scenario
def test_recording_does_not_change_the_trial(
    collision: tuple[TrialRecord, RecordingReader],
) -> None:
    recorded, _ = collision
    unrecorded = run_trial(_request(COLLISION_SEED))
    assert unrecorded.rrd is None and recorded.rrd is not None
    assert recorded.comparable() == unrecorded.comparable()


@pytest.mark.ci_scenario
def test_the_file_verifies_and_stays_small(
    collision: tuple[TrialRecord, RecordingReader],
) -> None:
    _, reader = collision
    assert "verified" in verify_recording(reader.path)
    assert reader.path.stat().st_size < 10e6


@pytest.mark.ci_scenario
def test_every_geom_is_a_static_shape_of_its_body(
    collision: tuple[TrialRecord, RecordingReader],
) -> None:
    _, reader = collision
    shapes = model_shapes(cached_rig(SCENE, OBJECT).sim.model)
    for shape in shapes:
        entity = f"{body_entity(shape.body)}/{shape.name}"
        archetypes = reader.archetypes(entity, static=True)
        assert "Transform3D" in archetypes, entity
        assert {"Boxes3D", "Cylinders3D"} & set(archetypes), (entity, archetypes)
        assert not reader.archetypes(entity, static=False), f"{entity} not static"
    bodies = {s.body for s in shapes}
    assert {"base_link", "arm_roll_link", "hand_palm_link", "table", OBJECT} <= bodies
    (top,) = [s for s in shapes if s.name == "table_top"]
    assert reader.rows(f"{WORLD_BODIES}/table/table_top", "Boxes3D:half_sizes")[0][
        1
    ] == [pytest.approx(top.size.tolist())]


@pytest.mark.ci_scenario
def test_moving_bodies_have_a_pose_per_tick_fixed_ones_one(
    collision: tuple[TrialRecord, RecordingReader],
) -> None:
    record, reader = collision
    end_s = record.sim_time_s + HOLD_S
    times, translations, quaternions = reader.transforms(body_entity("base_link"))
    ticks = np.round(np.arange(0.0, end_s - 1e-9, 0.1), 6)
    assert set(ticks) <= set(np.round(times, 6)), "a pose at every tick, hold too"
    assert np.all(np.isfinite(translations)) and np.all(np.isfinite(quaternions))
    assert np.linalg.norm(quaternions, axis=1) == pytest.approx(1.0)
    # The base aligns with the table during the trial, and the hand reaches out.
    assert np.linalg.norm(translations[-1] - translations[0]) > 0.02
    _, hand, _ = reader.transforms(body_entity("hand_palm_link"))
    assert np.linalg.norm(hand[-1] - hand[0]) > 0.2
    times, _, _ = reader.transforms(body_entity("table"))
    assert np.all(np.isnan(times)), "the table's pose is logged once, static"
    assert reader.archetypes(body_entity("table"), static=False) == ()


@pytest.mark.ci_scenario
def test_true_object_pose_over_time_beside_the_estimate(
    collision: tuple[TrialRecord, RecordingReader],
) -> None:
    record, reader = collision
    times, translations, _ = reader.transforms(OBJECT_TRUE)
    assert len(times) >= record.ticks
    # The box rests on the table top (0.74 m) near where the robot estimated it.
    assert np.all(np.abs(translations[:, 2] - 0.74) < 0.01)
    ((_, estimate),) = reader.points("world/object/estimate")
    assert np.linalg.norm(estimate[0, :2] - translations[-1, :2]) < 0.1
    assert "TransformAxes3D" in reader.archetypes(OBJECT_TRUE, static=True)


@pytest.mark.ci_scenario
def test_the_collision_is_a_contact_point_with_a_force_arrow(
    collision: tuple[TrialRecord, RecordingReader],
) -> None:
    record, reader = collision
    assert record.failure is not None
    arrows = reader.arrows(f"{WORLD_CONTACTS}/robot_environment/forces")
    hits = [(t, o, v) for t, o, v in arrows if len(v)]
    assert hits, "no robot-environment contact recorded"
    t_hit, origins, vectors = max(hits, key=lambda h: np.linalg.norm(h[2]))
    assert t_hit is not None
    # Sampled at the control rate while touching: the hardest hit lies within the
    # two ticks before the robot's own senses stopped it, and its arrow shows the
    # true force (here a firm touch, stopped before it became a strong collision).
    assert record.failure.sim_time_s - 0.2 < t_hit <= record.failure.sim_time_s
    peak_N = np.linalg.norm(vectors, axis=1).max() / CONTACT_ARROW_M_PER_N
    assert peak_N > 10.0
    assert peak_N <= record.referee.max_table_force_N + 1e-3
    assert origins[0, 2] == pytest.approx(0.74, abs=0.01), "on the table top"
    labels = dict(
        reader.rows(f"{WORLD_CONTACTS}/robot_environment/forces", "Arrows3D:labels")
    )
    assert any("table_top" in label for label in labels[t_hit])
    points = dict(reader.points(f"{WORLD_CONTACTS}/robot_environment/points"))
    assert points[t_hit] == pytest.approx(origins)
    # Cleared once the robot eased off: within half a second there is no contact.
    after = [v for t, _, v in arrows if t is not None and t_hit < t <= t_hit + 0.5]
    assert after and len(after[-1]) == 0


@pytest.mark.ci_scenario
def test_what_the_robot_senses_is_plotted_with_the_safety_limits(
    collision: tuple[TrialRecord, RecordingReader],
) -> None:
    record, reader = collision
    for entity, names in SENSING_SERIES.items():
        assert reader.series_names(entity) == names, entity
        assert all("[" in n for n in names), "a unit in every legend name"
    times, wrist = reader.scalar_rows("plots/forces/wrist")
    assert wrist.shape[1] == 4
    # At the control rate (10 ms), on through the judge's hold.
    assert np.diff(times) == pytest.approx(0.01)
    assert times[-1] > record.sim_time_s + HOLD_S - 0.05
    assert np.abs(wrist[:, :3]).max() > 0.0
    # The referee's line and its ground truth, beside what the robot senses.
    _, strong = reader.scalar_rows("plots/forces/strong_collision")
    assert np.all(strong == 40.0)
    t_true, true = reader.scalar_rows("plots/forces/true_contact")
    assert len(t_true) == len(strong)
    assert true[:, 0].max() == pytest.approx(record.referee.max_table_force_N, abs=1e-3)
    # The sensed value that tripped the stop crosses its limit at the failure.
    assert record.failure is not None
    limits = cached_rig(SCENE, OBJECT).robot.server.params.safety.moving
    t_flex, flex = reader.scalar_rows("plots/safety/shoulder_effort")
    _, flex_limit = reader.scalar_rows("plots/safety/shoulder_effort/limit")
    assert np.all(flex_limit == limits.flex_effort_Nm)
    _, lift_limit = reader.scalar_rows("plots/safety/arm_lift_effort/limit")
    assert np.all(lift_limit == limits.lift_effort_N)
    # The server stops within the tick before the skill reports the failure.
    t_fail = record.failure.sim_time_s
    at_stop = (t_flex > t_fail - 0.1 - 1e-6) & (t_flex <= t_fail + 1e-6)
    if "shoulder effort" in record.failure.message:
        assert np.abs(flex[at_stop, 0]).max() > limits.flex_effort_Nm
    _, opening = reader.scalar_rows("plots/gripper/opening")
    assert 0.0 < opening.min() <= opening.max() < 0.2


@pytest.mark.ci_scenario
def test_plots_are_split_by_what_they_measure(
    collision: tuple[TrialRecord, RecordingReader],
) -> None:
    _, reader = collision
    views = {v.origin: v for v in reader.views() if v.kind == "TimeSeries"}
    assert set(views) == {root for root, _ in PLOT_VIEWS}
    for root, _ in PLOT_VIEWS:
        assert reader.entities_under(root), f"nothing plotted under {root}"
    assert {"m_cap", "sigma_min", "sigma_low", "sigma_high"} == {
        e.rsplit("/", 1)[1] for e in reader.entities_under("plots/wholebody")
    }
    _, sigma_low = reader.scalar_rows("plots/wholebody/sigma_low")
    assert len(set(sigma_low[:, 0])) == 1, "sigma_l is a constant line"
    assert reader.series_names("plots/hand/planned/x") == ("planned x [m]",)


@pytest.mark.ci_scenario
def test_tree_lanes_are_in_preorder_root_first(
    collision: tuple[TrialRecord, RecordingReader],
) -> None:
    _, reader = collision
    root = build_tree(load_trial_tree(_request(COLLISION_SEED)), default_registry())
    paths = [node_path(n) for n in preorder(root)]
    lanes = lane_entities(paths)
    assert lanes[0] == f"{TREE_LANES}/0_pick_up"
    assert list(reader.entities_under(TREE_LANES)) == sorted(lanes)
    assert sorted(lanes) == list(lanes)
    (view,) = [v for v in reader.views() if v.kind == "StateTimeline"]
    assert view.contents == tuple(f"+ {lane}" for lane in lanes)
    assert reader.states(lanes[0])[-1][1] == "FAILURE"


@pytest.mark.ci_scenario
def test_camera_frames_at_detection_and_at_the_failure(
    collision: tuple[TrialRecord, RecordingReader],
) -> None:
    record, reader = collision
    assert record.failure is not None
    failure_s = pytest.approx(record.failure.sim_time_s)
    rgb = reader.image_times(CAMERA_RGB)
    assert len(rgb) >= 2 and (rgb[0] or 0.0) < 1.0, "one at the detection"
    assert rgb[-1] == failure_s
    assert reader.image_times(CAMERA_DEPTH)[-1] == failure_s
    assert reader.image_times(CAMERA_OVERVIEW) == (failure_s,)
    (world,) = [v for v in reader.views() if v.kind == "3D"]
    assert "EyeControls3D:look_target" in world.properties


def test_a_successful_grasp_records_the_fingers_on_the_object(tmp_path: Path) -> None:
    rrd = tmp_path / "success.rrd"
    record = run_trial(_request(SUCCESS_SEED, rrd))
    assert record.status == "success", record.failure
    reader = RecordingReader(rrd)
    verify_recording(rrd)
    grips = [v for _, _, v in reader.arrows(f"{WORLD_CONTACTS}/robot_object/forces")]
    assert max(len(v) for v in grips) >= 2, "both fingers on the box"
    _, fingers = reader.scalar_rows("plots/fingers/force")
    assert fingers.max(axis=0).min() > 1.0, "each finger pressed [N]"
    _, translations, _ = reader.transforms(OBJECT_TRUE)
    carried = np.linalg.norm(translations[-1] - translations[0])
    assert carried > 0.1, "the box went with the hand"
    assert CAMERA_OVERVIEW not in reader.entity_paths, "no failure, no overview"
    assert not any(
        len(v)
        for _, _, v in reader.arrows(f"{WORLD_CONTACTS}/robot_environment/forces")
    )


@pytest.mark.skipif(shutil.which("chromium") is None, reason="needs chromium")
def test_the_screenshot_script_shows_the_viewer(tmp_path: Path) -> None:
    out = tmp_path / "collision.png"
    done = subprocess.run(
        [
            sys.executable,
            str(REPO_ROOT / "docs/recording/screenshot.py"),
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        check=False,
        timeout=600,
        cwd=REPO_ROOT,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(data) > 100_000, "an empty viewer is a much smaller picture"
