"""Referee: ground truth for judging, updated every physics step."""

from __future__ import annotations

import math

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


def _python_observe(
    s: np.ndarray, table_at: int, env_at: list[int], base_at: int, maxima: list[float]
) -> bool:
    """The referee's update as it was before it was compiled, word for word."""

    def norm(i: int) -> float:
        return math.sqrt(s[i] * s[i] + s[i + 1] * s[i + 1] + s[i + 2] * s[i + 2])

    table = norm(table_at)
    env = table
    for i in env_at:
        env = max(env, norm(i))
    maxima[0] = max(maxima[0], table)
    maxima[1] = max(maxima[1], env)
    maxima[2] = max(maxima[2], norm(base_at))
    return bool(s[base_at - 1] > 0)


def test_the_compiled_contact_maxima_are_the_python_ones() -> None:
    # Random readings in every sensor slot, some periods with large forces on one
    # sensor only: the same maxima, bit for bit, and the same base contact flag.
    from world._referee_kernel import contact_forces, observe

    rng = np.random.default_rng(5)
    table_at, env_at, base_at = 1, [5, 9, 13], 17
    maxima, reference = np.zeros(3), [0.0, 0.0, 0.0]
    for _ in range(500):
        s = rng.normal(0.0, 3.0, 20) * (rng.random(20) < 0.7)
        s[int(rng.integers(20))] *= 50.0
        touching = observe(s, table_at, np.array(env_at), base_at, maxima)
        assert touching == _python_observe(s, table_at, env_at, base_at, reference)
        assert maxima.tolist() == reference
        table, env = contact_forces(s, table_at, np.array(env_at))
        assert (table, env) <= (reference[0], reference[1])
    assert min(reference) > 0.0
