"""The README's quickstart runs as written (STYLE principle 20)."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from common import REPO_ROOT

README = (REPO_ROOT / "README.md").read_text()
MAX_QUICKSTART_LINES = 15


def _block(tag: str) -> str:
    match = re.search(rf"<!-- quickstart: {tag} -->\n```\w+\n(.*?)```", README, re.S)
    assert match, f"README has no quickstart block {tag!r}"
    return match.group(1)


def test_quickstart_is_short() -> None:
    lines = (_block("cli") + _block("python")).strip().splitlines()
    assert len(lines) <= MAX_QUICKSTART_LINES


def test_setup_commands_come_first() -> None:
    first_block = README.split("```")[1]
    assert "make demo" in first_block and "make test" in first_block


@pytest.mark.slow
@pytest.mark.ci_scenario
def test_cli_quickstart_runs(tmp_path: Path) -> None:
    script = _block("cli").replace("\\\n", " ")
    commands = [
        line for line in script.splitlines() if line.startswith(".venv/bin/lucy")
    ]
    assert commands, "the CLI quickstart has no lucy command"
    for command in commands:
        argv = shlex.split(command.replace("out/", f"{tmp_path}/"))
        argv[0] = str(Path(sys.executable).parent / "lucy")
        result = subprocess.run(
            argv, cwd=REPO_ROOT, capture_output=True, text=True, check=False
        )
        assert result.returncode in (0, 1), result.stderr  # 1: the task may fail
        assert "referee:" in result.stdout
    assert (tmp_path / "mug.rrd").exists() and (tmp_path / "mug.png").exists()


@pytest.mark.slow
@pytest.mark.ci_scenario
def test_python_quickstart_runs() -> None:
    result = subprocess.run(
        [sys.executable, "-c", _block("python")],
        cwd=REPO_ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    status, *_ = result.stdout.split()
    assert status in ("success", "failure")
