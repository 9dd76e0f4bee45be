"""``lucy primitive learn | rollout | plot`` end to end, and their exit codes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from common.paths import configs_dir
from executive.cli import main
from primitives import load_demonstration, load_primitive

DEMO = configs_dir() / "demos" / "synthetic" / "grasp_coffee.csv"
#: The rollout must end at the requested goal within this [m] (one duration:
#: the phase is 0.01 there, so a little forcing is left).
END_TOL = 5e-3


@pytest.fixture(scope="module")
def learned(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("cli") / "p.yaml"
    assert (
        main(["primitive", "learn", str(DEMO), "--out", str(out), "--basis", "30"]) == 0
    )
    return out


def test_learn_writes_a_primitive_with_provenance(learned: Path) -> None:
    dmp = load_primitive(learned)
    assert dmp.n_basis == 30 and dmp.formulation == "hoffmann"
    assert dmp.provenance is not None
    assert dmp.provenance.demonstrations == (
        "configs/demos/synthetic/grasp_coffee.csv",
    )
    assert dmp.provenance.synthetic and "SYNTHETIC" in dmp.provenance.note
    assert dmp.frame == "base_footprint"


def test_learn_options(tmp_path: Path) -> None:
    out = tmp_path / "p.yaml"
    args = [
        "primitive",
        "learn",
        str(DEMO),
        "--out",
        str(out),
        "--formulation",
        "ijspeert",
    ]
    assert main([*args, "--regression", "lwr", "--dims", "x,z", "--frame", "odom"]) == 0
    dmp = load_primitive(out)
    assert (dmp.formulation, dmp.dims, dmp.frame) == ("ijspeert", ("x", "z"), "odom")
    assert dmp.learning is not None and dmp.learning.regression == "lwr"


def test_rollout_writes_rows(learned: Path, tmp_path: Path) -> None:
    out = tmp_path / "traj.csv"
    goal = "0.6,0.0,0.5,-1.5708,0,0"
    code = main(
        [
            "primitive",
            "rollout",
            str(learned),
            "--out",
            str(out),
            f"--goal={goal}",
            "--duration",
            "4",
            "--dt",
            "0.02",
        ]
    )
    assert code == 0
    trajectory = load_demonstration(out)
    assert trajectory.dims == ("x", "y", "z", "roll", "pitch", "yaw")
    assert trajectory.t.size == 201 and trajectory.t[-1] == pytest.approx(4.0)
    assert (
        np.max(np.abs(trajectory.y[-1] - np.array([float(v) for v in goal.split(",")])))
        < END_TOL
    )


def test_plot_writes_a_png(learned: Path, tmp_path: Path) -> None:
    out = tmp_path / "fig.png"
    assert (
        main(
            ["primitive", "plot", str(learned), "--out", str(out), "--demo", str(DEMO)]
        )
        == 0
    )
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_finds_the_demonstration_from_the_provenance(
    learned: Path, tmp_path: Path
) -> None:
    out = tmp_path / "fig.png"
    assert main(["primitive", "plot", str(learned), "--out", str(out)]) == 0
    assert out.is_file()


@pytest.mark.parametrize(
    "args",
    [
        ["rollout", "{p}", "--out", "{tmp}/t.csv", "--goal=1,2"],
        ["rollout", "{p}", "--out", "{tmp}/t.csv", "--start=a,b,c,d,e,f"],
        ["rollout", "{p}", "--out", "{tmp}/t.csv", "--duration", "-1"],
        ["rollout", "{tmp}/missing.yaml", "--out", "{tmp}/t.csv"],
        ["learn", "{tmp}/missing.csv", "--out", "{tmp}/p.yaml"],
        ["learn", str(DEMO), "--out", "{tmp}/p.yaml", "--dims", "x,w"],
    ],
)
def test_bad_input_exits_2(
    learned: Path, tmp_path: Path, args: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    filled = [a.format(p=learned, tmp=tmp_path) for a in args]
    try:
        code = main(["primitive", *filled])
    except SystemExit as exc:  # a bad flag value: argparse's one-line error
        code = int(exc.code or 0)
    assert code == 2
    err = capsys.readouterr().err
    assert err.startswith("lucy") and " error: " in err
    assert len(err.strip().splitlines()) == 1
