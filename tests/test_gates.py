"""The CI gates bite: a layering break, a lint error and a type error each fail.

Each test copies the project's configuration into a temporary directory with a small
package tree that breaks one rule, runs the real tool there and expects a failure;
the same tree without the break passes, so the test can fail both ways.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent


def _tool(name: str) -> str:
    path = BIN / name
    if not path.exists():
        pytest.fail(f"{name} is not installed next to {sys.executable}")
    return str(path)


#: Stub modules every planted tree has: the packages and the modules the
#: import-linter contracts name (pyproject.toml).
STUBS = (
    "common/__init__.py",
    "primitives/__init__.py",
    "world/__init__.py",
    "world/referee.py",
    "world/perception/__init__.py",
    "world/wholebody/__init__.py",
    "skills/__init__.py",
    "executive/__init__.py",
)


def _project(tmp_path: Path, files: dict[str, str]) -> Path:
    """A copy of pyproject.toml plus the packages as stubs, plus ``files``."""
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    for rel in STUBS:
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(f'"""The {rel} stub."""\n')
    for rel, text in files.items():
        (tmp_path / rel).write_text(text)
    return tmp_path


def _run(cmd: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(cwd)}
    return subprocess.run(
        cmd, cwd=cwd, env=env, capture_output=True, text=True, check=False
    )


BAD_TYPES = '"""Bad type."""\n\n\ndef f() -> int:\n    """F."""\n    return "x"\n'
GOOD_TYPES = '"""Good type."""\n\n\ndef f() -> int:\n    """F."""\n    return 1\n'
UPWARD_IMPORT = (
    '"""Breaks the layering."""\n\nimport executive\n\n__all__ = ("executive",)\n'
)
DOWNWARD_IMPORT = (
    '"""Respects the layering."""\n\nimport world\n\n__all__ = ("world",)\n'
)


@pytest.mark.parametrize(
    ("text", "passes"), [(UPWARD_IMPORT, False), (DOWNWARD_IMPORT, True)]
)
def test_lint_imports_rejects_upward_import(
    tmp_path: Path, text: str, passes: bool
) -> None:
    target = "world/bad.py" if not passes else "executive/good.py"
    project = _project(tmp_path, {target: text})
    result = _run([_tool("lint-imports"), "--no-cache"], project)
    assert (result.returncode == 0) is passes, result.stdout + result.stderr


@pytest.mark.parametrize(
    ("text", "passes"),
    [
        ('"""Unused import."""\n\nimport os\n', False),
        ('"""Used import."""\n\nimport os\n\n__all__ = ("os",)\n', True),
    ],
)
def test_ruff_rejects_unused_import(tmp_path: Path, text: str, passes: bool) -> None:
    project = _project(tmp_path, {"world/mod.py": text})
    result = _run([_tool("ruff"), "check", "--no-cache", "."], project)
    assert (result.returncode == 0) is passes, result.stdout + result.stderr


@pytest.mark.parametrize(("text", "passes"), [(BAD_TYPES, False), (GOOD_TYPES, True)])
def test_mypy_rejects_type_error(tmp_path: Path, text: str, passes: bool) -> None:
    project = _project(tmp_path, {"world/mod.py": text})
    result = _run(
        [_tool("mypy"), "--no-incremental", "--cache-dir", os.devnull], project
    )
    assert (result.returncode == 0) is passes, result.stdout + result.stderr


def _imports(module: str, *, in_function: bool = False) -> str:
    if in_function:
        body = f"def f() -> None:\n    import {module}  # noqa: F401\n"
    else:
        body = f"import {module}\n\n__all__ = ({module.partition('.')[0]!r},)\n"
    return f'"""Imports {module}."""\n\n{body}'


@pytest.mark.parametrize(
    ("target", "imported", "passes"),
    [
        ("skills/reads_truth.py", "world.referee", False),
        ("world/perception/reads_truth.py", "world.referee", False),
        ("world/wholebody/reads_truth.py", "world.referee", False),
        ("skills/senses.py", "world.perception", True),
        ("executive/judges.py", "world.referee", True),
    ],
)
def test_lint_imports_keeps_ground_truth_from_skills_and_perception(
    tmp_path: Path, target: str, imported: str, passes: bool
) -> None:
    project = _project(tmp_path, {target: _imports(imported)})
    result = _run([_tool("lint-imports"), "--no-cache"], project)
    assert (result.returncode == 0) is passes, result.stdout + result.stderr
    if not passes:
        assert "BROKEN" in result.stdout and "referee" in result.stdout


@pytest.mark.parametrize("circular", [True, False])
def test_lint_imports_rejects_an_import_circle_in_primitives(
    tmp_path: Path, circular: bool
) -> None:
    # b imports a at the top; a imports b inside a function (a deferred import
    # hides a circle from Python, not from the gate).
    files = {
        "primitives/a.py": _imports("primitives.b", in_function=True)
        if circular
        else '"""A."""\n',
        "primitives/b.py": _imports("primitives.a"),
    }
    project = _project(tmp_path, files)
    result = _run([_tool("lint-imports"), "--no-cache"], project)
    assert (result.returncode == 0) is not circular, result.stdout + result.stderr
