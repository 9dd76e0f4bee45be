"""Primitive YAML files: exact round trip, validation with file and line."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from common.errors import InputError
from common.paths import configs_dir
from primitives import (
    DMP,
    PrimitiveFileError,
    Provenance,
    UnsupportedSchemaError,
    load_primitive,
    save_primitive,
)
from tests.primitives.conftest import smooth_demo


@pytest.fixture(scope="module")
def saved(tmp_path_factory: pytest.TempPathFactory) -> tuple[DMP, Path]:
    demo = smooth_demo(n=300)
    dmp = DMP.learn(
        demo.t,
        demo.y,
        dims=("x", "y", "z", "roll", "pitch", "yaw"),
        provenance=Provenance(demonstrations=("a.csv",), synthetic=True, note="test"),
    )
    path = save_primitive(dmp, tmp_path_factory.mktemp("p") / "p.yaml")
    return dmp, path


def test_round_trip_is_exact(saved: tuple[DMP, Path]) -> None:
    dmp, path = saved
    loaded = load_primitive(path)
    assert loaded.dims == dmp.dims and loaded.formulation == dmp.formulation
    assert np.array_equal(loaded.weights, dmp.weights)
    assert np.array_equal(loaded.basis.widths, dmp.basis.widths)
    assert loaded.learning == dmp.learning and loaded.provenance == dmp.provenance
    assert np.array_equal(loaded.rollout().y, dmp.rollout().y)


def _edit(path: Path, tmp_path: Path, old: str, new: str) -> Path:
    text = path.read_text()
    assert old in text
    target = tmp_path / "edited.yaml"
    target.write_text(text.replace(old, new, 1))
    return target


def _line_of(path: Path, prefix: str) -> int:
    return next(
        i
        for i, line in enumerate(path.read_text().splitlines(), 1)
        if line.startswith(prefix)
    )


def test_unknown_schema_version(saved: tuple[DMP, Path], tmp_path: Path) -> None:
    path = _edit(saved[1], tmp_path, "schema_version: 1", "schema_version: 2")
    with pytest.raises(UnsupportedSchemaError) as info:
        load_primitive(path)
    assert isinstance(info.value, InputError)
    assert info.value.found == 2 and info.value.supported == (1,)
    assert info.value.line == _line_of(path, "schema_version")
    assert "lucy primitive learn" in str(info.value)


@pytest.mark.parametrize(
    "case",
    [
        (
            "frame: base_footprint",
            "frame: base_footprint\ncolour: red",
            "colour",
            "unknown key",
        ),
        ("formulation: hoffmann", "formulation: schaal", "formulation", "hoffmann"),
        (
            "dims: [x, y, z, roll, pitch, yaw]",
            "dims: [x, y, z, roll, pitch]",
            "start",
            "5 dims",
        ),
        ("n_basis: 50", "n_basis: 40", "  centres", "n_basis is 40"),
        ("duration_s: 5.0", "duration_s: -5.0", "duration_s", "> 0"),
        ("duration_s: 5.0", "duration_s: .nan", "duration_s", "finite number"),
        ("  yaw: [", "  yawn: [", "weights", "missing yaw"),
    ],
)
def test_invalid_files_name_the_line(
    saved: tuple[DMP, Path], tmp_path: Path, case: tuple[str, str, str, str]
) -> None:
    old, new, prefix, words = case
    path = _edit(saved[1], tmp_path, old, new)
    with pytest.raises(PrimitiveFileError) as info:
        load_primitive(path)
    assert words in str(info.value)
    assert info.value.line == _line_of(path, prefix)
    assert str(path) in str(info.value)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(PrimitiveFileError, match="not found"):
        load_primitive(tmp_path / "none.yaml")


def test_shipped_primitives_load_and_say_they_are_synthetic() -> None:
    files = sorted((configs_dir() / "primitives").glob("grasp_*.yaml"))
    assert len(files) >= 2
    for path in files:
        dmp = load_primitive(path)
        assert dmp.dims == ("x", "y", "z", "roll", "pitch", "yaw")
        assert dmp.frame == "base_footprint"
        assert dmp.provenance is not None and dmp.provenance.synthetic
        assert all(
            d.startswith("configs/demos/synthetic/")
            for d in dmp.provenance.demonstrations
        )
