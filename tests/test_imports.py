"""Every module imports on its own, first: no import cycle hides behind import order.

A cycle between two modules works when a third one happens to be imported first
and breaks when a user imports one of the two directly. Each module is imported
here with none of Lucy's packages loaded (third-party libraries stay loaded, so
this is fast).
"""

from __future__ import annotations

import importlib
import pkgutil
import sys

import pytest

PACKAGES = ("common", "primitives", "world", "skills", "executive")


def _modules() -> list[str]:
    names: list[str] = []
    for package in PACKAGES:
        names.append(package)
        module = importlib.import_module(package)
        names += [
            info.name
            for info in pkgutil.walk_packages(module.__path__, prefix=f"{package}.")
        ]
    return names


def _forget_lucy() -> None:
    for name in list(sys.modules):
        if name.split(".")[0] in PACKAGES:
            del sys.modules[name]


@pytest.mark.parametrize("name", _modules())
def test_module_imports_first(name: str) -> None:
    saved = dict(sys.modules)
    _forget_lucy()
    try:
        importlib.import_module(name)
    finally:
        _forget_lucy()
        sys.modules.update(saved)
