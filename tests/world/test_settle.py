"""Every object settles on both tables and stays put for 5 s."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from world import Sim, available_objects, load_scene_spec
from world.referee import Referee

STAY_S = 5.0  # the hold time
DRIFT_TOL_M = 1e-3  # resting objects do not creep
TILT_TOL_RAD = 0.02  # nor tip over
REST_HEIGHT_TOL_M = 2e-3  # they rest on the top (soft contact depth + release gap)
TABLES = ("dining_table", "coffee_table")
#: Objects most likely to roll or rock; also checked with sleeping disabled, so
#: staying put does not rely on MuJoCo freezing bodies at rest.
ROLLY = ("light_ball", "stress_ball", "pringles_can", "bowl", "cup", "duct_tape")


def _stays_put(sim: Sim) -> None:
    referee = Referee(sim)
    sim.reset(4)
    start = referee.object_pose()
    assert abs(referee.object_height_m()) < REST_HEIGHT_TOL_M
    assert referee.object_contacts().table and not referee.object_held()
    sim.advance(STAY_S)
    end = referee.object_pose()
    assert np.linalg.norm(end[:3, 3] - start[:3, 3]) < DRIFT_TOL_M
    cos = np.clip((np.trace(start[:3, :3].T @ end[:3, :3]) - 1) / 2, -1, 1)
    assert np.arccos(cos) < TILT_TOL_RAD
    assert end[2, 2] > np.cos(TILT_TOL_RAD)  # still upright


@pytest.mark.parametrize("name", available_objects())
@pytest.mark.parametrize("table", TABLES)
def test_object_settles_and_stays_put(table: str, name: str) -> None:
    with Sim.load(table, name) as sim:
        _stays_put(sim)


@pytest.mark.parametrize("name", ROLLY)
@pytest.mark.parametrize("table", TABLES)
def test_object_stays_put_without_sleeping(table: str, name: str) -> None:
    scene = load_scene_spec(table)
    scene = dataclasses.replace(
        scene, physics=dataclasses.replace(scene.physics, sleep=False)
    )
    with Sim.load(scene, name) as sim:
        _stays_put(sim)
