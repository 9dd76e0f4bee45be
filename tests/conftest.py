"""Shared fixtures: a clean py_trees blackboard for every test; the skills' rig.

Hypothesis runs derandomized (the same examples every run, so `make test` is
reproducible like everything else here); ``HYPOTHESIS_PROFILE=explore`` draws new
examples each run, to look for new counterexamples.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from typing import TYPE_CHECKING

import py_trees
import pytest
from hypothesis import settings

os.environ.setdefault("MUJOCO_GL", "egl")

settings.register_profile("default", derandomize=True)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))

if TYPE_CHECKING:
    from executive.trial.rig import Rig


@pytest.fixture(autouse=True)
def clear_blackboard() -> Iterator[None]:
    """Reset the blackboard so no test sees another's keys."""
    py_trees.blackboard.Blackboard.clear()
    yield
    py_trees.blackboard.Blackboard.clear()


@pytest.fixture(scope="module")
def rig() -> Rig:
    """The process's cached rig the skill tests drive: the dining table with the
    noodle box (tests/skills/robot_rig.py: SCENE, OBJECT). Built once per process.
    """
    from executive.trial.rig import cached_rig
    from tests.skills.robot_rig import OBJECT, SCENE

    return cached_rig(SCENE, OBJECT)
