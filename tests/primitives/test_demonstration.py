"""Demonstration CSV files: every bad file gets one message with file, line, fix."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from common.errors import InputError
from common.paths import configs_dir
from executive.cli import main
from primitives import (
    PAPER_DIMS,
    DemonstrationError,
    Trajectory,
    load_demonstration,
    smooth_demonstration,
    write_trajectory_csv,
)
from primitives.demonstration import estimate_noise

HEADER = "t,x,y,z,roll,pitch,yaw"
#: Relative error of the noise estimate for 300 samples (its deviation is ~6 %).
NOISE_ESTIMATE_TOL = 0.25
#: The smoothed motion must be closer to the truth than the samples by this factor
#: (RMS; over 200 seeds per noise level, 1e-4 to 1e-2, the gain was 1.33 at worst,
#: at the smallest noise where the spline's bias counts most; 2-3.5 typically).
SMOOTHING_GAIN = 1.2


def _rows(n: int = 20) -> list[str]:
    return [f"{0.1 * i:.3f},{0.01 * i},0,0.8,0,0,0" for i in range(n)]


def _write(tmp_path: Path, lines: list[str]) -> Path:
    path = tmp_path / "demo.csv"
    path.write_text("\n".join(lines) + "\n")
    return path


def test_reads_header_metadata_and_rows(tmp_path: Path) -> None:
    path = _write(
        tmp_path, ["# synthetic: true", "# frame: base_footprint", HEADER, *_rows()]
    )
    demo = load_demonstration(path)
    assert demo.dims == PAPER_DIMS
    assert demo.t.shape == (20,) and demo.y.shape == (20, 6)
    assert demo.synthetic and demo.metadata["frame"] == "base_footprint"
    assert load_demonstration(path, dims=("z", "x")).dims == ("z", "x")


def test_shipped_synthetic_demonstrations_say_so() -> None:
    for path in sorted((configs_dir() / "demos" / "synthetic").glob("*.csv")):
        demo = load_demonstration(path, dims=PAPER_DIMS)
        assert demo.synthetic, path


@pytest.mark.parametrize(
    ("lines", "line", "words"),
    [
        ([], None, "empty"),
        (["# only a comment"], None, "empty"),
        (["t,x,y,z", *[f"{i},0,0,0" for i in range(20)]], 1, "missing column"),
        (["x,t", *_rows()], 1, "not 't'"),
        ([HEADER, *_rows(5)], 1, "at least 10"),
        ([HEADER, *_rows(12), "1.1,0,0,nan,0,0,0"], 14, "not finite"),
        ([HEADER, *_rows(12), "0.5,0,0,0.8,0,0,0"], 14, "not after"),
        ([HEADER, *_rows(12), "5,0,0,0.8,0,0"], 14, "fields"),
        ([HEADER, *_rows(12), "5,0,abc,0.8,0,0,0"], 14, "not a number"),
        ([HEADER, "0,0,0,0,3.1,0,0", "0.1,0,0,0,-3.1,0,0", *_rows(12)[2:]], 3, "wrap"),
        (["t,x,x", *_rows()], 1, "repeated"),
    ],
)
def test_bad_files_name_file_line_and_fix(
    tmp_path: Path, lines: list[str], line: int | None, words: str
) -> None:
    path = _write(tmp_path, lines)
    with pytest.raises(DemonstrationError) as info:
        load_demonstration(path, dims=PAPER_DIMS)
    error = info.value
    assert isinstance(error, InputError)
    assert error.source == str(path)
    assert error.line == line
    assert words in str(error)
    assert error.fix


def test_missing_columns_list_the_expected_header(tmp_path: Path) -> None:
    path = _write(tmp_path, ["t,x,y,z", *[f"{i},0,0,0" for i in range(20)]])
    with pytest.raises(DemonstrationError) as info:
        load_demonstration(path, dims=PAPER_DIMS)
    assert "roll, pitch, yaw" in info.value.problem
    assert "t,x,y,z,roll,pitch,yaw" in str(info.value)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(DemonstrationError, match="not found"):
        load_demonstration(tmp_path / "nope.csv")


def test_cli_exits_2_with_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _write(tmp_path, [HEADER, *_rows(12), "1.1,0,0,nan,0,0,0"])
    assert (
        main(["primitive", "learn", str(path), "--out", str(tmp_path / "p.yaml")]) == 2
    )
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert f"{path}:14" in err and "not finite" in err


def test_trajectory_csv_round_trip(tmp_path: Path) -> None:
    t = np.linspace(0, 1, 11)
    y = np.column_stack([t, t**2])
    trajectory = Trajectory(t=t, y=y, yd=y, ydd=y, dims=("x", "z"))
    path = write_trajectory_csv(
        trajectory, tmp_path / "out.csv", metadata={"frame": "f"}
    )
    demo = load_demonstration(path)
    assert demo.dims == ("x", "z") and demo.metadata["frame"] == "f"
    assert np.array_equal(demo.t, t) and np.array_equal(demo.y, y)


@settings(max_examples=15, deadline=None)
@given(sigma=st.floats(1e-4, 1e-2), seed=st.integers(0, 2**32 - 1))
def test_noise_is_estimated_and_smoothed_away(sigma: float, seed: int) -> None:
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 6.0, 300)
    s = t / 6.0
    truth = np.column_stack(
        [0.3 * (10 * s**3 - 15 * s**4 + 6 * s**5), 0.05 * np.sin(np.pi * s)]
    )
    noisy = truth + rng.normal(0.0, sigma, truth.shape)
    estimate = estimate_noise(noisy)
    assert np.all(np.abs(estimate / sigma - 1.0) < NOISE_ESTIMATE_TOL)
    smoothed = smooth_demonstration(t, noisy)
    error = np.sqrt(np.mean((smoothed.y - truth) ** 2, axis=0))
    assert np.all(error < sigma / SMOOTHING_GAIN)


def test_clean_samples_are_interpolated() -> None:
    t = np.linspace(0.0, 2.0, 200)
    s = t / 2.0
    y = np.column_stack([10 * s**3 - 15 * s**4 + 6 * s**5, np.full_like(t, 0.8)])
    smoothed = smooth_demonstration(t, y, n_samples=200)
    assert np.max(np.abs(smoothed.y - y)) < 1e-9
    assert np.max(np.abs(smoothed.yd[:, 1])) < 1e-9
