"""docs/perception.md and docs/demonstrations.md stay true: their examples run."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from common import REPO_ROOT
from world.demonstrator.spec import load_demo_spec

DOCS = REPO_ROOT / "docs"


def _blocks(name: str, language: str) -> list[str]:
    text = (DOCS / name).read_text()
    return re.findall(rf"```{language}\n(.*?)```", text, flags=re.S)


def test_perception_quickstart_runs(capsys: pytest.CaptureFixture[str]) -> None:
    (code,) = _blocks("perception.md", "python")
    exec(compile(code, "docs/perception.md", "exec"), {})
    assert capsys.readouterr().out.strip()


def test_demonstration_file_example_is_valid(tmp_path: Path) -> None:
    (example,) = _blocks("demonstrations.md", "yaml")
    path = tmp_path / "example.yaml"
    path.write_text(example)
    spec = load_demo_spec(path)
    assert spec.name == "grasp_dining" and len(spec.path) == 3
