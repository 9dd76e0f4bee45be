"""Grasp physics: a correct sideways grasp lifts and holds; a poor one can slip.

Every run drives the robot only through HSR commands from the scene's start pose:
base to 0.10 m behind the grasp pose, arm to the grasp configuration (from
HSRKinematics and a small IK), base forward, close, lift 0.10 m, then 10 s of
transport (back up, turn, drive sideways, stop).
"""

from __future__ import annotations

import pytest

from tests.world.grasping import fits_gripper, hold_test
from world import HSR, HSRKinematics, Sim, available_objects
from world.referee import Referee

SLIP_TOL_M = 0.01  # the object moves < 1 cm in the hand over the 10 s of transport
LIFTED_M = 0.05  # held at least this far above the table at the end
APPROACH_FORCE_TOL_N = 1.0  # a correct approach does not touch the table
QUICK = {
    ("dining_table", "salt_box"),
    ("coffee_table", "mug"),
    ("dining_table", "sponge"),
}
TABLES = ("dining_table", "coffee_table")


def _cases() -> list[object]:
    return [
        pytest.param(
            t, o, marks=() if (t, o) in QUICK else (pytest.mark.slow,), id=f"{t}-{o}"
        )
        for t in TABLES
        for o in available_objects()
    ]


@pytest.mark.parametrize(("table", "name"), _cases())
def test_correct_sideways_grasp_holds_through_transport(
    table: str, name: str, kin: HSRKinematics
) -> None:
    with Sim.load(table, name) as sim:
        if not fits_gripper(sim):
            pytest.skip(f"{name} is wider than the 0.137 m opening: no sideways grasp")
        result = hold_test(sim, HSR(sim), Referee(sim), kin)
    assert result.ik_error < 1e-5
    assert result.max_table_force_approach_N < APPROACH_FORCE_TOL_N
    assert result.held_after_lift
    assert result.held_after_transport
    assert result.height_after_transport_m > LIFTED_M
    assert result.slip_m < SLIP_TOL_M


def test_the_bowl_does_not_fit() -> None:
    with Sim.load("dining_table", "bowl") as sim:
        assert not fits_gripper(sim)
    with Sim.load("dining_table", "mug") as sim:
        assert fits_gripper(sim)


@pytest.mark.parametrize(
    ("name", "offset_m"),
    [
        pytest.param("light_ball", (0.0, 0.0, 0.025), id="ball-2.5cm-high"),
        pytest.param(
            "stress_ball",
            (-0.03, 0.0, 0.0),
            id="ball-3cm-shallow",
            marks=pytest.mark.slow,
        ),
        pytest.param(
            "cup", (-0.03, 0.0, 0.0), id="cup-3cm-shallow", marks=pytest.mark.slow
        ),
    ],
)
def test_a_grasp_a_few_centimetres_off_on_a_small_object_slips(
    name: str, offset_m: tuple[float, float, float], kin: HSRKinematics
) -> None:
    with Sim.load("dining_table", name) as sim:
        result = hold_test(sim, HSR(sim), Referee(sim), kin, offset_m=offset_m)
    assert not result.held_after_transport
    assert result.height_after_transport_m < LIFTED_M


def test_the_same_offset_on_a_box_still_holds(kin: HSRKinematics) -> None:
    with Sim.load("dining_table", "toy") as sim:
        result = hold_test(sim, HSR(sim), Referee(sim), kin, offset_m=(0.0, 0.0, 0.025))
    assert result.held_after_transport and result.slip_m < SLIP_TOL_M
