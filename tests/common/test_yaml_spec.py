"""YAML specs: unknown keys, wrong types and missing files name the file and line."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import pytest

from common import SPEC_CONFIG, ConfigError, load_yaml, parse_spec


@dataclass(frozen=True, slots=True, kw_only=True)
class Inner:
    __pydantic_config__ = SPEC_CONFIG
    width_m: float
    kind: Literal["box", "sphere"] = "box"


@dataclass(frozen=True, slots=True, kw_only=True)
class Outer:
    __pydantic_config__ = SPEC_CONFIG
    name: str
    parts: tuple[Inner, ...] = ()


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "spec.yaml"
    path.write_text(text)
    return path


def test_valid_file_parses(tmp_path: Path) -> None:
    path = _write(tmp_path, "name: a\nparts:\n  - {width_m: 0.5, kind: sphere}\n")
    spec = parse_spec(Outer, load_yaml(path), source=path)
    assert spec == Outer(name="a", parts=(Inner(width_m=0.5, kind="sphere"),))


def test_unknown_key_lists_allowed_keys_and_line(tmp_path: Path) -> None:
    path = _write(tmp_path, "name: a\nparts:\n  - width_m: 0.5\n    colour: red\n")
    with pytest.raises(ConfigError) as info:
        parse_spec(Outer, load_yaml(path), source=path)
    err = info.value
    assert err.line == 4
    assert "colour" in err.problem
    assert err.choices == ("width_m", "kind")
    assert f"{path}:4" in str(err)


def test_wrong_type_names_the_key(tmp_path: Path) -> None:
    path = _write(tmp_path, "name: a\nparts:\n  - width_m: wide\n")
    with pytest.raises(ConfigError) as info:
        parse_spec(Outer, load_yaml(path), source=path)
    assert info.value.line == 3
    assert "parts.0.width_m" in str(info.value)


def test_bad_literal_lists_choices(tmp_path: Path) -> None:
    path = _write(tmp_path, "name: a\nparts:\n  - {width_m: 1, kind: cone}\n")
    with pytest.raises(ConfigError) as info:
        parse_spec(Outer, load_yaml(path), source=path)
    assert "'box'" in str(info.value) and "'sphere'" in str(info.value)


def test_missing_key(tmp_path: Path) -> None:
    path = _write(tmp_path, "parts: []\n")
    with pytest.raises(ConfigError) as info:
        parse_spec(Outer, load_yaml(path), source=path)
    assert "missing required key 'name'" in str(info.value)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(ConfigError) as info:
        load_yaml(tmp_path / "nope.yaml", what="scene")
    assert "scene not found" in str(info.value)


def test_syntax_error_has_line(tmp_path: Path) -> None:
    path = _write(tmp_path, "name: a\nparts: [\n  {width_m: 1\n")
    with pytest.raises(ConfigError) as info:
        load_yaml(path)
    assert info.value.line is not None
    assert "not valid YAML" in str(info.value)


def test_empty_file(tmp_path: Path) -> None:
    path = _write(tmp_path, "")
    with pytest.raises(ConfigError, match="is empty"):
        load_yaml(path)
