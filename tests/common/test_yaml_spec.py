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


def test_a_tag_is_refused_at_its_line(tmp_path: Path) -> None:
    path = _write(tmp_path, "name: a\nparts:\n  - !!python/object {width_m: 1}\n")
    with pytest.raises(ConfigError, match="YAML tag") as info:
        load_yaml(path)
    assert info.value.line == 3


def test_nesting_past_the_limit_is_refused_at_its_line(tmp_path: Path) -> None:
    # Block nesting, one level a line: the check stops it, not Python's recursion
    # limit (the composer recurses once per level).
    from common.yaml_spec import MAX_YAML_DEPTH

    text = (
        "".join(f"{'  ' * i}k{i}:\n" for i in range(MAX_YAML_DEPTH + 5))
        + "  " * (MAX_YAML_DEPTH + 5)
        + "v\n"
    )
    with pytest.raises(ConfigError, match=f"more than {MAX_YAML_DEPTH} levels") as info:
        load_yaml(_write(tmp_path, text))
    assert info.value.line == MAX_YAML_DEPTH + 1


def test_an_alias_bomb_is_refused_before_it_is_built(tmp_path: Path) -> None:
    lines = ["name: a", 'a0: &a0 ["x","x","x","x","x","x","x","x","x"]']
    lines += [f"a{i}: &a{i} [{','.join([f'*a{i - 1}'] * 9)}]" for i in range(1, 8)]
    with pytest.raises(ConfigError, match="aliases") as info:
        load_yaml(_write(tmp_path, "\n".join(lines) + "\n"))
    assert info.value.line is not None


def test_empty_file(tmp_path: Path) -> None:
    path = _write(tmp_path, "")
    with pytest.raises(ConfigError, match="is empty"):
        load_yaml(path)


def test_a_file_read_again_is_an_equal_document_of_its_own(tmp_path: Path) -> None:
    # Parsed documents are kept by their text: a second read is a copy, with the
    # lines, that the first reader's changes do not reach.
    path = _write(tmp_path, "name: a\nparts:\n  - {width_m: 1, kind: box}\n")
    first = load_yaml(path)
    first["parts"][0]["width_m"] = 9
    first["extra"] = 1
    second = load_yaml(path)
    assert second == {"name": "a", "parts": [{"width_m": 1, "kind": "box"}]}
    assert second.lc.key("parts") == (1, 0)  # line 2 (0-based 1), column 1
    assert second["parts"][0].lc.key("kind") == (2, 17)
    assert second is not load_yaml(path)
    # An edited file is read again.
    path.write_text("name: b\nparts: []\n")
    assert load_yaml(path) == {"name": "b", "parts": []}
    # A file that does not parse fails every time, not only the first.
    path.write_text("name: [\n")
    for _ in range(2):
        with pytest.raises(ConfigError, match="not valid YAML"):
            load_yaml(path)


@pytest.mark.parametrize(
    "name",
    [
        "configs/perception/appearance.yaml",
        "configs/tasks/pick_and_place_adaptive.yaml",
        "configs/scenes/kitchen.yaml",
        "configs/primitives/grasp_dining.yaml",
    ],
)
def test_the_copy_a_reader_gets_is_what_a_deep_copy_would_be(name: str) -> None:
    # The cache's copy is built node by node (deepcopy was slower than parsing):
    # the same values, types, lines and columns as copy.deepcopy of the parse.
    import copy

    from common import REPO_ROOT
    from common.yaml_spec import _PARSED

    path = REPO_ROOT / name
    got = load_yaml(path)
    want = copy.deepcopy(_PARSED[path.read_text(encoding="utf-8")])
    nodes = 0

    def same(a: object, b: object, loc: tuple[object, ...]) -> None:
        nonlocal nodes
        nodes += 1
        assert type(a) is type(b), loc
        if hasattr(b, "lc"):
            where = (a.lc.line, a.lc.col, a.lc.data)  # type: ignore[attr-defined]
            assert where == (b.lc.line, b.lc.col, b.lc.data), loc
        if isinstance(b, dict):
            assert list(a) == list(b), loc  # type: ignore[call-overload]
            for key in b:
                same(a[key], b[key], (*loc, key))  # type: ignore[index]
        elif isinstance(b, list):
            assert len(a) == len(b), loc  # type: ignore[arg-type]
            for i, (x, y) in enumerate(zip(a, b, strict=True)):  # type: ignore[call-overload]
                same(x, y, (*loc, i))
        else:
            assert a == b, loc

    same(got, want, ())
    assert nodes > 20
