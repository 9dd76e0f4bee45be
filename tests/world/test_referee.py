"""Referee: ground truth for judging, updated every physics step."""

from __future__ import annotations

import numpy as np
import pytest

from world import HSR, Sim
from world.referee import Referee

HEIGHT_TOL_M = 2e-3  # resting objects sink < 2 mm into the top


@pytest.fixture(scope="module")
def scene() -> tuple[Sim, HSR, Referee]:
    sim = Sim.load("coffee_table", "toy")
    return sim, HSR(sim), Referee(sim)


def test_observes_every_control_period(scene: tuple[Sim, HSR, Referee]) -> None:
    sim, _, referee = scene
    assert referee.period_s == sim.scene.robot.driver_period_s
    assert Referee(sim, period_s=sim.timestep_s).period_s == sim.timestep_s


def test_resting_object_is_on_the_table_and_not_held(
    scene: tuple[Sim, HSR, Referee],
) -> None:
    sim, _, referee = scene
    info = sim.reset(3)
    report = referee.report()
    assert not report.object_held
    assert abs(report.object_height_m) < HEIGHT_TOL_M
    np.testing.assert_allclose(report.object_position_m, info.object_position_m)
    contacts = referee.object_contacts()
    assert contacts.table and not (
        contacts.left_finger or contacts.right_finger or contacts.robot
    )
    T = referee.object_pose()
    np.testing.assert_allclose(T[:3, 3], info.object_position_m)


def test_peak_force_is_kept_until_reset(scene: tuple[Sim, HSR, Referee]) -> None:
    sim, hsr, referee = scene
    sim.reset(3)
    hsr.command_base_velocity(0.2, 0.0, 0.0)  # the column meets the table's edge
    sim.advance(3.0)
    hsr.command_base_velocity(-0.2, 0.0, 0.0)
    sim.advance(2.0)
    assert referee.robot_environment_force_N() == 0.0  # backed off
    peak = referee.max_robot_table_force_N
    assert peak > 10.0
    assert referee.max_robot_environment_force_N >= peak
    sim.reset(3)
    assert referee.max_robot_table_force_N == 0.0


def test_object_mask_is_empty_when_looking_away(
    scene: tuple[Sim, HSR, Referee],
) -> None:
    sim, hsr, referee = scene
    sim.reset(3)
    assert referee.object_mask().sum() > 0
    hsr.command_head(1.5, 0.0)
    sim.advance(2.0)
    assert referee.object_mask().sum() == 0
