"""Shared fixtures of the world tests."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from ruamel.yaml import YAML

from world import HSRKinematics

FACTS_PATH = Path(__file__).with_name("hsrb_facts.yaml")


@pytest.fixture(scope="session")
def facts() -> Any:
    """The HSR facts the model is checked against (tests/world/hsrb_facts.yaml)."""
    return YAML(typ="safe").load(FACTS_PATH.read_text())


@pytest.fixture(scope="session")
def kin() -> HSRKinematics:
    """One Pinocchio model for the whole session (building it takes ~50 ms)."""
    return HSRKinematics()
