"""Recording demonstrations in simulation, and the chain record -> learn -> roll out.

The default suite records the dining-table demonstration once (about 10 s); the
coffee-table one runs with the slow tests.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from common import REPO_ROOT, configs_dir
from executive.cli import main
from primitives import (
    PrimitiveLibrary,
    default_library_path,
    load_demonstration,
    load_primitive,
)
from world.demonstrator.path import DemonstratorPath
from world.demonstrator.recorder import record_demonstration
from world.demonstrator.spec import load_demo_spec

#: The issue's bounds on the tracked path against the demonstrator's true path.
POSITION_RMS_TOL_M = 0.005
ORIENTATION_RMS_TOL_DEG = 2.0
#: The issue's bound on record -> learn -> roll out against the demonstrated path.
CHAIN_TOL_M = 0.01
#: The true path written beside the recording is the file's path itself: the
#: mocap body is put exactly there, and the true pose is expressed in the base
#: frame of the moment, which the base servo holds to a few micrometres.
TRUE_PATH_TOL_M = 2e-5
#: Re-recording reproduces the shipped CSV (deterministic sim and renderer); 1 mm
#: leaves room for small changes of the robot model that move the head.
REPRODUCE_TOL_M = 1e-3

DEMOS = configs_dir() / "demos"


def _record(tmp: Path, name: str) -> tuple[Path, Path]:
    out, truth = tmp / f"{name}.csv", tmp / f"{name}_true.csv"
    spec = DEMOS / f"{name}.yaml"
    code = main(["demo", "record", str(spec), "--out", str(out), "--truth", str(truth)])
    assert code == 0
    return out, truth


@pytest.fixture(scope="module")
def dining(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    return _record(tmp_path_factory.mktemp("dining"), "grasp_dining")


def _rotations(y: NDArray[np.float64]) -> Rotation:
    return Rotation.from_euler("xyz", y[:, 3:6])


def _check_recording(name: str, out: Path, truth: Path) -> None:
    demo, true = load_demonstration(out), load_demonstration(truth)
    assert demo.metadata["frames"].startswith("181 taken, 181 with the board")
    assert demo.metadata["recorded_from"] == f"configs/demos/{name}.yaml"
    assert np.array_equal(demo.t, true.t)
    # The true path is the demonstration file's path at the frames' instants.
    path = DemonstratorPath(load_demo_spec(DEMOS / f"{name}.yaml").path)
    assert np.max(np.abs(true.y[:, :3] - path.positions(true.t))) < TRUE_PATH_TOL_M
    error = np.linalg.norm(demo.y[:, :3] - true.y[:, :3], axis=1)
    position_rms = float(np.sqrt(np.mean(error**2)))
    angle = (_rotations(true.y).inv() * _rotations(demo.y)).magnitude()
    orientation_rms = math.degrees(float(np.sqrt(np.mean(angle**2))))
    assert position_rms < POSITION_RMS_TOL_M
    assert orientation_rms < ORIENTATION_RMS_TOL_DEG


def _check_chain(name: str, out: Path, tmp: Path) -> None:
    primitive, rollout = tmp / f"{name}.yaml", tmp / f"{name}_rollout.csv"
    assert main(["primitive", "learn", str(out), "--out", str(primitive)]) == 0
    assert main(["primitive", "rollout", str(primitive), "--out", str(rollout)]) == 0
    dmp = load_primitive(primitive)
    assert dmp.provenance is not None and not dmp.provenance.synthetic
    planned = load_demonstration(rollout)
    path = DemonstratorPath(load_demo_spec(DEMOS / f"{name}.yaml").path)
    error = np.linalg.norm(planned.y[:, :3] - path.positions(planned.t), axis=1)
    assert planned.t[-1] == pytest.approx(path.duration_s, abs=0.01)
    assert float(np.max(error)) < CHAIN_TOL_M


def test_recorded_path_matches_the_demonstrators_true_path(
    dining: tuple[Path, Path],
) -> None:
    _check_recording("grasp_dining", *dining)


def test_record_learn_rollout_reproduces_the_demonstrated_path(
    dining: tuple[Path, Path], tmp_path: Path
) -> None:
    _check_chain("grasp_dining", dining[0], tmp_path)


def test_shipped_recording_is_what_the_recorder_gives(
    dining: tuple[Path, Path],
) -> None:
    fresh = load_demonstration(dining[0])
    shipped = load_demonstration(DEMOS / "grasp_dining.csv")
    assert np.array_equal(fresh.t, shipped.t)
    assert np.max(np.abs(fresh.y[:, :3] - shipped.y[:, :3])) < REPRODUCE_TOL_M


@pytest.mark.slow
def test_coffee_table_recording_and_chain(tmp_path: Path) -> None:
    out, truth = _record(tmp_path, "grasp_coffee")
    _check_recording("grasp_coffee", out, truth)
    _check_chain("grasp_coffee", out, tmp_path)


def test_library_uses_the_recorded_primitives() -> None:
    library = PrimitiveLibrary.load(default_library_path())
    for name, table in (("grasp_dining", "dining"), ("grasp_coffee", "coffee")):
        dmp = library.primitive(name)
        assert dmp.provenance is not None and not dmp.provenance.synthetic
        csv = f"configs/demos/grasp_{table}.csv"
        assert dmp.provenance.demonstrations == (csv,)
        assert f"configs/demos/grasp_{table}.yaml" in dmp.provenance.note
        demo = load_demonstration(REPO_ROOT / csv)
        assert demo.metadata["recorded_from"] == f"configs/demos/grasp_{table}.yaml"


def test_frames_without_the_board_are_skipped_and_counted(
    tmp_path: Path,
) -> None:
    text = (DEMOS / "grasp_dining.yaml").read_text()
    head, _, _ = text.partition("path:")
    # The board moves sideways out of the head camera's view within one second.
    leaving = head + (
        "path:\n"
        "  - {t_s: 0.0, xyz_m: [0.45, 0.0, 0.80]}\n"
        "  - {t_s: 1.0, xyz_m: [0.45, 1.20, 0.80]}\n"
    )
    spec_path = tmp_path / "leaving.yaml"
    spec_path.write_text(leaving)
    recording = record_demonstration(load_demo_spec(spec_path))
    assert recording.n_frames == 31
    assert 0 < recording.n_skipped < recording.n_frames
    assert recording.t_s.size + recording.n_skipped == recording.n_frames
    # The board is seen first, then lost: the skipped frames are the late ones.
    assert recording.t_s.max() < recording.skipped_times_s.min()
    assert recording.position_rms_m() < POSITION_RMS_TOL_M


def _bulge(name: str) -> float:
    """Largest height of the primitive's x-z path above its start-goal chord [m]."""
    dmp = PrimitiveLibrary.load(default_library_path()).primitive(name)
    y = dmp.rollout(dt=0.01).y
    x, z = y[:, 0], y[:, 2]
    chord = z[0] + (z[-1] - z[0]) * (x - x[0]) / (x[-1] - x[0])
    above, below = float(np.max(z - chord)), float(np.min(z - chord))
    return above if above > -below else below


def test_dining_primitive_is_concave_and_coffee_primitive_convex() -> None:
    # The paper's two approaches: over the table edge then down (above the
    # chord), and down early then level (below it), by several centimetres.
    assert _bulge("grasp_dining") > 0.02
    assert _bulge("grasp_coffee") < -0.02
