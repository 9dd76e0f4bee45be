"""The committed constraints file pins every dependency, and the venv matches it."""

from __future__ import annotations

import re
import tomllib
from importlib import metadata

import pytest

from common.paths import REPO_ROOT

CONSTRAINTS = REPO_ROOT / "constraints.txt"


def _canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _lines() -> list[str]:
    text = CONSTRAINTS.read_text(encoding="utf-8")
    stripped = (raw.split("#", 1)[0].strip() for raw in text.splitlines())
    return [line for line in stripped if line]


def _pins() -> dict[str, str]:
    pins: dict[str, str] = {}
    for line in _lines():
        name, _, version = line.partition("==")
        pins[_canonical(name)] = version
    return pins


def _declared() -> list[str]:
    project = tomllib.loads((REPO_ROOT / "pyproject.toml").read_text())["project"]
    requirements = list(project["dependencies"])
    for extra in project["optional-dependencies"].values():
        requirements += extra
    names = (re.split(r"[<>=!~ \[;]", r, maxsplit=1)[0] for r in requirements)
    return [_canonical(name) for name in names]


def test_every_pin_is_exact() -> None:
    for line in _lines():
        assert re.fullmatch(r"[A-Za-z0-9_.\-]+==[A-Za-z0-9_.+\-]+", line), line


def test_every_declared_dependency_is_pinned() -> None:
    pins = _pins()
    missing = [name for name in _declared() if name not in pins]
    assert not missing, f"add to constraints.txt: {missing}"


@pytest.mark.parametrize("name", ["mujoco", "rerun-sdk", "pin", "py-trees", "numpy"])
def test_installed_version_is_the_pinned_one(name: str) -> None:
    # The APIs that change most often: a venv made without the constraints (or an
    # upgrade not committed to constraints.txt) is caught here.
    assert metadata.version(name) == _pins()[name]
