"""Sim: fixed timestep, controllers at their rates, resets, bit-for-bit determinism."""

from __future__ import annotations

import numpy as np
import pytest

from common import InputError
from world import HSR, ControllerPeriodError, Sim
from world.referee import Referee
from world.scene.placement import ObjectPlacement

SETTLED_SPEED = 1e-3  # [m/s] the object is at rest after reset


@pytest.fixture(scope="module")
def sim() -> Sim:
    return Sim.load("dining_table", "noodle_box")


class Recorder:
    def __init__(self, period_s: float) -> None:
        self.period_s = period_s
        self.times: list[float] = []

    def update(self, time_s: float) -> None:
        self.times.append(time_s)


def test_timestep_and_time(sim: Sim) -> None:
    sim.reset(0)
    assert sim.time_s == 0.0
    sim.step(3)
    assert sim.time_s == pytest.approx(3 * sim.timestep_s)
    sim.advance(0.1)
    assert sim.step_index == 3 + round(0.1 / sim.timestep_s)


def test_controllers_run_at_their_own_rates(sim: Sim) -> None:
    fast, slow = Recorder(sim.timestep_s), Recorder(0.02)
    sim.reset(0)
    sim.add_controller(fast)
    sim.add_controller(slow)
    try:
        sim.advance(0.1)
    finally:
        sim.remove_controller(fast)
        sim.remove_controller(slow)
    assert fast.times == pytest.approx([k * sim.timestep_s for k in range(20)])
    assert slow.times == pytest.approx([0.0, 0.02, 0.04, 0.06, 0.08])


def test_period_not_a_multiple_of_the_timestep_is_rejected(sim: Sim) -> None:
    with pytest.raises(ControllerPeriodError) as info:
        sim.add_controller(Recorder(0.0123))
    assert isinstance(info.value, InputError)
    assert "whole" in str(info.value)
    with pytest.raises(ControllerPeriodError):
        sim.add_controller(Recorder(0.0))
    with pytest.raises(ControllerPeriodError):
        sim.advance(0.0071)


def test_reset_places_inside_the_region_and_settles(sim: Sim) -> None:
    region = sim.scene.scene.placement
    for seed in range(5):
        info = sim.reset(seed)
        p = info.placement
        assert (
            region.x_from_near_edge_m[0]
            <= p.x_from_near_edge_m
            <= region.x_from_near_edge_m[1]
        )
        assert region.y_m[0] <= p.y_m <= region.y_m[1]
        adr = sim.index.qvel_adr(f"{sim.scene.object_body}_joint")
        assert np.linalg.norm(sim.data.qvel[adr : adr + 3]) < SETTLED_SPEED


def test_seeds_give_different_placements(sim: Sim) -> None:
    placements = {sim.reset(seed).placement for seed in range(10)}
    assert len(placements) == 10


def test_explicit_placement_is_used(sim: Sim) -> None:
    want = ObjectPlacement(x_from_near_edge_m=0.1, y_m=0.05, yaw_rad=0.3)
    assert sim.reset(0, placement=want).placement == want


def test_reset_hooks_run_after_settling(sim: Sim) -> None:
    seen: list[float] = []
    sim.add_reset_hook(lambda: seen.append(sim.time_s))
    sim.reset(1)
    assert seen == [0.0]


def _trial(sim: Sim, hsr: HSR, seed: int) -> bytes:
    sim.reset(seed)
    hsr.command_base_velocity(0.15, -0.05, 0.3)
    hsr.command_joint_velocities({"arm_flex_joint": -0.3, "arm_lift_joint": 0.05})
    hsr.open_gripper()
    sim.advance(1.0)
    hsr.grasp(5.0)
    sim.advance(0.5)
    d = sim.data
    return b"".join(
        np.ascontiguousarray(a).tobytes()
        for a in (d.qpos, d.qvel, d.act, d.ctrl, d.sensordata)
    )


def test_same_seed_same_state_bit_for_bit() -> None:
    first, second = Sim.load("coffee_table", "mug"), Sim.load("coffee_table", "mug")
    hsr_a, hsr_b = HSR(first), HSR(second)
    Referee(first)  # an observer must not change the physics
    a = _trial(first, hsr_a, 11)
    assert a == _trial(second, hsr_b, 11)  # two Sims
    assert a == _trial(first, hsr_a, 11)  # the same Sim, reset again
    assert a != _trial(first, hsr_a, 12)
