"""Shared fixtures: a clean py_trees blackboard for every test."""

from __future__ import annotations

import os
from collections.abc import Iterator

import py_trees
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")


@pytest.fixture(autouse=True)
def clear_blackboard() -> Iterator[None]:
    """Reset the blackboard so no test sees another's keys."""
    py_trees.blackboard.Blackboard.clear()
    yield
    py_trees.blackboard.Blackboard.clear()
