"""Soft objects: their contacts give in proportion to the force; rigid ones barely.

The sponge and the stress ball carry ``softness`` (a stiffness per contact point): the
object stays one rigid body and its contacts are springs (docs/world.md, "Soft
objects"). Pressed on the table by a known force, and squeezed by the HSR's grip
(placed in the gripper as test_grasp.py does, through HSR commands only), each
contact's force over its depth is the stated stiffness, and the squeeze grows with
the grip force. A rigid box under the same grip barely gives.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass

import mujoco
import numpy as np
import pytest

from tests.world.grasping import (
    APPROACH_M,
    SHOULDER_Y_M,
    TEST_DEPTH_M,
    correct_grasp_point,
    drive_base_to,
    grasp_yaw,
    solve_ik,
    wait_joints,
)
from world import (
    ARM_JOINTS,
    HSR,
    HSRKinematics,
    ObjectPlacement,
    Sim,
    WorldConfigError,
    load_object_spec,
    load_scene_spec,
)
from world.robot.names import LEFT_FINGER_ROOT, RIGHT_FINGER_ROOT
from world.robot.spec import load_robot_spec
from world.scene.compose import (
    OBJECT_SOLIMP,
    OBJECT_SOLREF_TIMESTEPS,
    SOFT_OBJECT_SOLIMP,
    compose_spec,
)
from world.scene.objects import SoftnessSpec

SOFT = ("sponge", "stress_ball")
#: A rigid box of ordinary mass for the control (0.52 kg).
RIGID = "salt_box"
#: Downward forces pressing the object on the table [N].
PRESS_FORCES_N = (0.5, 1.0, 2.0)
#: Grip forces per finger [N]; 10 N is the robot file's default grip.
GRIP_FORCES_N = (3.0, 6.0, 10.0)
#: On the static table a contact's force / depth is the stated stiffness exactly
#: (the contact's inverse mass is the object's alone), up to the solver [-].
TABLE_STIFFNESS_TOL = 0.03
#: Against a finger the finger's own inverse mass (4 kg^-1, next to the sponge's
#: 161 and the ball's 40) makes a contact up to 10 % softer (2.5 % and 9 %) [-].
FINGER_SOFTENING = 0.10
#: ... and 5 % either way for the solver with a moving finger [-].
FINGER_SOLVER_TOL = 0.05
#: Contacts shallower than this are left out of the force / depth ratios (edge
#: points of a face contact carry little and their ratio is noise) [m].
MIN_DEPTH_M = 2e-4
#: Under the 10 N grip a soft object visibly gives: the two sides together sink at
#: least this far (sponge ~10 mm, stress ball ~15 mm) [m].
SOFT_SQUEEZE_M = 0.008
#: ... and a rigid box less than this (measured ~0.3 mm) [m].
RIGID_SQUEEZE_M = 0.001
#: Settling time after each change of the grip force [s].
GRIP_SETTLE_S = 1.5


@dataclass(frozen=True)
class Squeeze:
    """What one grip force did: the opening and every object-finger contact."""

    force_N: float
    width_m: float
    depth_m: float  # deepest left contact + deepest right contact
    contacts: tuple[tuple[float, float], ...]  # (depth [m], normal force [N])


def _object_contacts(sim: Sim, bodies: set[int]) -> list[tuple[float, float]]:
    """(depth, normal force) of each contact between the object and ``bodies``."""
    m, d = sim.model, sim.data
    obj = sim.index.body_id(sim.scene.object_body)
    found = []
    for i in range(d.ncon):
        c = d.contact[i]
        pair = {int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])}
        if obj in pair and pair & bodies:
            f = np.zeros(6)
            mujoco.mj_contactForce(m, d, i, f)
            found.append((-float(c.dist), float(f[0])))
    return found


def _put_in_gripper(sim: Sim, hsr: HSR, kin: HSRKinematics) -> None:
    """Drive the open hand around the object standing on the table (grasping.py)."""
    yaw = grasp_yaw(sim)
    info = sim.reset(
        0,
        placement=ObjectPlacement(
            x_from_near_edge_m=TEST_DEPTH_M, y_m=0.0, yaw_rad=yaw
        ),
    )
    target = correct_grasp_point(sim, info.object_position_m, yaw)
    limits = {j: hsr.joint_limits(j) for j in ARM_JOINTS}
    seed = dict(hsr.configuration(sim.scene.scene.pregrasp_configuration))
    seed["odom_x"] = target[0] - 0.45
    q, error = solve_ik(kin, target, seed, target[1] - SHOULDER_Y_M, limits)
    assert error < 1e-5
    arm = {j: q[j] for j in ARM_JOINTS}
    hsr.open_gripper()
    drive_base_to(sim, hsr, q["odom_x"] - APPROACH_M, q["odom_y"])
    high = {"arm_lift_joint": arm["arm_lift_joint"] + 0.15}
    for goal in (high, {**arm, **high}, arm):
        hsr.command_joint_positions(goal)
        wait_joints(sim, hsr, goal)
    drive_base_to(sim, hsr, q["odom_x"], q["odom_y"])


@functools.cache
def _squeezes(name: str, soft: bool = True) -> tuple[Squeeze, ...]:
    """Grip the object on the dining table at each of GRIP_FORCES_N, in turn."""
    spec = load_object_spec(name)
    if not soft:
        spec = dataclasses.replace(spec, softness=None)
    with Sim.load("dining_table", spec) as sim:
        hsr = HSR(sim)
        _put_in_gripper(sim, hsr, HSRKinematics())
        left = set(sim.index.subtree_body_ids(LEFT_FINGER_ROOT))
        right = set(sim.index.subtree_body_ids(RIGHT_FINGER_ROOT))
        hsr.grasp(GRIP_FORCES_N[-1])  # close at the full grip: light ones close slowly
        sim.advance(GRIP_SETTLE_S)
        result = []
        for force in GRIP_FORCES_N:
            hsr.grasp(force)
            sim.advance(GRIP_SETTLE_S)
            sides = [_object_contacts(sim, fingers) for fingers in (left, right)]
            assert all(sides), f"{name} is not between both fingers at {force} N"
            result.append(
                Squeeze(
                    force_N=force,
                    width_m=hsr.gripper_width_m(),
                    depth_m=sum(max(r for r, _ in side) for side in sides),
                    contacts=tuple(sides[0] + sides[1]),
                )
            )
    return tuple(result)


def _stiffness(name: str) -> float:
    softness = load_object_spec(name).softness
    assert softness is not None
    return softness.stiffness_N_per_m


@pytest.mark.parametrize("name", SOFT)
def test_pressed_on_the_table_each_contact_is_the_stated_spring(name: str) -> None:
    scene = load_scene_spec("dining_table")
    scene = dataclasses.replace(  # a pushed body must not be frozen asleep
        scene, physics=dataclasses.replace(scene.physics, sleep=False)
    )
    stiffness = _stiffness(name)
    with Sim.load(scene, name) as sim:
        sim.reset(0)
        obj = sim.index.body_id(sim.scene.object_body)
        table = {sim.index.body_id(sim.scene.table_body)}
        weight = float(sim.model.body_mass[obj]) * 9.81
        depths = []
        for force in PRESS_FORCES_N:
            sim.data.xfrc_applied[obj, 2] = -force
            sim.advance(1.0)
            contacts = _object_contacts(sim, table)
            total = sum(f for _, f in contacts)
            assert total == pytest.approx(force + weight, rel=0.01)
            for depth, f in contacts:
                if depth > MIN_DEPTH_M:
                    assert f / depth == pytest.approx(
                        stiffness, rel=TABLE_STIFFNESS_TOL
                    )
            depths.append(max(r for r, _ in contacts))
    assert depths == sorted(depths) and depths[0] < depths[-1]
    # Linear: twice the load (weight included), twice the depth.
    loads = [f + weight for f in PRESS_FORCES_N]
    assert depths[-1] / depths[0] == pytest.approx(
        loads[-1] / loads[0], rel=TABLE_STIFFNESS_TOL
    )


@pytest.mark.parametrize("name", SOFT)
def test_the_grip_squeezes_a_soft_object_more_the_harder_it_grips(name: str) -> None:
    squeezes = _squeezes(name)
    widths = [s.width_m for s in squeezes]
    depths = [s.depth_m for s in squeezes]
    assert widths == sorted(widths, reverse=True)
    assert depths == sorted(depths)
    assert squeezes[-1].depth_m > SOFT_SQUEEZE_M
    # The fingertip gap closes by what the contacts sink in (pads rigid).
    closed = widths[0] - widths[-1]
    sunk = depths[-1] - depths[0]
    assert closed == pytest.approx(sunk, rel=0.2)


@pytest.mark.parametrize("name", SOFT)
def test_each_finger_contact_is_the_stated_spring(name: str) -> None:
    stiffness = _stiffness(name)
    for squeeze in _squeezes(name):
        ratios = [f / r for r, f in squeeze.contacts if r > MIN_DEPTH_M]
        assert ratios
        for ratio in ratios:
            # Softer than stated by the finger's share of the inverse mass, never
            # stiffer.
            low = stiffness * (1.0 - FINGER_SOFTENING - FINGER_SOLVER_TOL)
            assert low < ratio < stiffness * (1.0 + FINGER_SOLVER_TOL)


def test_a_rigid_box_barely_gives_under_the_same_grip() -> None:
    assert load_object_spec(RIGID).softness is None
    squeezes = _squeezes(RIGID)
    assert max(s.depth_m for s in squeezes) < RIGID_SQUEEZE_M
    softest = min(_squeezes(name)[-1].depth_m for name in SOFT)
    assert softest > 5.0 * squeezes[-1].depth_m


def test_softness_not_mass_makes_the_sponge_give() -> None:
    # The same shape and mass without softness: MuJoCo's rigid contact on a 6 g
    # body gives ~2 mm per side at 10 N; the soft one gives over twice that.
    rigid_sponge = _squeezes("sponge", soft=False)[-1]
    assert _squeezes("sponge")[-1].depth_m > 2.0 * rigid_sponge.depth_m


def test_rigid_objects_keep_the_stiff_contact_and_soft_ones_get_springs() -> None:
    scene, robot = load_scene_spec("dining_table"), load_robot_spec("hsrb")
    stiff = OBJECT_SOLREF_TIMESTEPS * scene.physics.timestep_s
    for name in ("mug", "noodle_box", *SOFT):
        obj = load_object_spec(name)
        spec, _ = compose_spec(scene, obj, robot)
        geoms = [g for g in spec.geoms if g.name.startswith(f"{name}_geom_")]
        assert geoms
        for geom in geoms:
            if obj.softness is None:
                assert list(geom.solref) == [stiff, 1.0]
                assert list(geom.solimp) == list(OBJECT_SOLIMP)
            else:
                assert geom.solref[0] < 0.0 and geom.solref[1] < 0.0
                assert list(geom.solimp) == list(SOFT_OBJECT_SOLIMP)


def test_a_contact_too_stiff_to_integrate_is_refused_with_the_limit() -> None:
    scene, robot = load_scene_spec("dining_table"), load_robot_spec("hsrb")
    sponge = load_object_spec("sponge")
    too_stiff = dataclasses.replace(
        sponge, softness=SoftnessSpec(stiffness_N_per_m=5.0e4)
    )
    with pytest.raises(WorldConfigError) as info:
        compose_spec(scene, too_stiff, robot)
    assert "stiffness_N_per_m <=" in str(info.value)
    limit = float(str(info.value).split("stiffness_N_per_m <= ")[1].split(",")[0])
    ok = dataclasses.replace(sponge, softness=SoftnessSpec(stiffness_N_per_m=limit))
    compose_spec(scene, ok, robot)  # the stated limit itself is accepted
    assert math.isfinite(limit)
