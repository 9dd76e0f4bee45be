"""``lucy tree``: exit 0 and the tree when valid, exit 2 and one line when not."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import executive.trees
from executive.cli import main
from executive.commands import tree as tree_command
from tests.executive.helpers import write_tree
from tests.executive.stubs import STUBS

VALID = """
name: demo
args: {value: 1.0}
root:
  sequence: demo
  memory: true
  children:
    - {skill: write, params: {value: "{value}"}}
    - {skill: read}
"""


@pytest.fixture
def stub_registry(monkeypatch: pytest.MonkeyPatch) -> None:
    # `lucy tree` looks the registry up in executive.trees when it runs.
    monkeypatch.setattr(executive.trees, "default_registry", lambda: STUBS)


@pytest.mark.usefixtures("stub_registry")
def test_valid_tree_prints_and_exits_0(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write_tree(tmp_path, VALID)
    assert main(["tree", str(path), "--arg", "value=2.5"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("demo: valid (1 file(s))")
    assert "write" in out and "read" in out


@pytest.mark.usefixtures("stub_registry")
@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["--arg", "colour=red"], "no argument 'colour'; valid choices: value"),
        (["--arg", "value"], "--arg takes NAME=VALUE"),
        (["--arg", "value=fast"], "params of skill 'write': value: Input should be"),
    ],
)
def test_bad_input_exits_2_with_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], expected: str
) -> None:
    path = write_tree(tmp_path, VALID)
    assert main(["tree", str(path), *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert err.startswith("lucy: error: ")
    assert expected in err


def test_parse_arg_types() -> None:
    assert tree_command.parse_arg("n=3") == ("n", 3)
    assert tree_command.parse_arg("x=0.5") == ("x", 0.5)
    assert tree_command.parse_arg("flag=true") == ("flag", True)
    assert tree_command.parse_arg("object=coffee_cup") == ("object", "coffee_cup")


def test_real_process_reports_without_traceback(tmp_path: Path) -> None:
    # The shipped registry has no skill called 'write' yet: a clean exit 2.
    path = write_tree(tmp_path, "name: t\nroot: {skill: nope}\n")
    done = subprocess.run(
        [sys.executable, "-m", "executive.cli", "tree", str(path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert done.stderr.startswith(f"lucy: error: {path}:2: unknown skill 'nope'")
