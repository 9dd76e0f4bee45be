"""Scenes compose the robot, a table and any object; variations need only YAML."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import mujoco
import numpy as np
import pytest

from world import (
    PlacementError,
    Sim,
    available_objects,
    build_scene,
    load_object_spec,
    load_robot_spec,
    load_scene_spec,
)
from world.errors import WorldConfigError
from world.scene.spec import ObstacleSpec

TABLES = ("dining_table", "coffee_table")
REST_TOL_M = 2e-3  # an object at rest sinks < 2 mm into the top (soft contact + drop)


@pytest.mark.parametrize("table", TABLES)
def test_every_object_builds_on_every_table(table: str) -> None:
    scene, robot = load_scene_spec(table), load_robot_spec()
    for name in available_objects():
        built = build_scene(scene, load_object_spec(name), robot)
        m = built.model
        assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name) > 0
        assert m.opt.timestep == scene.physics.timestep_s
        assert built.table_top_z_m == scene.table.top_height_m


def test_servo_gains_come_from_the_robot_file() -> None:
    robot = load_robot_spec()
    robot = dataclasses.replace(
        robot,
        servos={
            **robot.servos,
            "arm_flex_joint": dataclasses.replace(
                robot.servos["arm_flex_joint"], kp=1234.0
            ),
        },
    )
    built = build_scene(load_scene_spec("dining_table"), load_object_spec("mug"), robot)
    act = built.model.actuator("arm_flex_joint")
    assert act.gainprm[0] == 1234.0 and act.biasprm[1] == -1234.0


def test_table_height_override_and_an_obstacle_from_yaml(tmp_path: Path) -> None:
    path = tmp_path / "variation.yaml"
    path.write_text(
        "extends: dining_table\nname: variation\ntable: {top_height_m: 0.70}\n"
        "obstacles:\n"
        "  - {name: crate, size_m: [0.10, 0.10, 0.15], center_xy_m: [0.0, 0.45]}\n"
    )
    with Sim.load(path, "salt_box") as sim:
        info = sim.reset(0)
        assert info.object_position_m[2] == pytest.approx(0.70, abs=REST_TOL_M)
        top = sim.model.geom("table_top")
        assert sim.data.geom_xpos[top.id][2] + top.size[2] == pytest.approx(0.70)
        crate = sim.data.geom_xpos[sim.index.geom_id("obstacle_crate")]
        np.testing.assert_allclose(crate, [0.85, 0.45, 0.775])
        assert "robot_obstacle_crate_contact" in sim.scene.sensors.robot_obstacles


def test_placement_that_cannot_avoid_an_obstacle_raises() -> None:
    scene = load_scene_spec("dining_table")
    wall = ObstacleSpec(name="cover", size_m=(0.78, 1.18, 0.05), center_xy_m=(0.0, 0.0))
    scene = dataclasses.replace(
        scene,
        obstacles=(wall,),
        placement=dataclasses.replace(scene.placement, max_attempts=5),
    )
    with Sim.load(scene, "toy") as sim, pytest.raises(PlacementError) as info:
        sim.reset(7)
    assert info.value.attempts == 5 and info.value.seed == 7
    assert "enlarge placement" in str(info.value)


def test_region_off_the_table_is_rejected() -> None:
    scene = load_scene_spec("coffee_table")
    scene = dataclasses.replace(
        scene,
        placement=dataclasses.replace(scene.placement, x_from_near_edge_m=(0.1, 0.9)),
    )
    with pytest.raises(WorldConfigError, match="not on the"):
        build_scene(scene, load_object_spec("mug"), load_robot_spec())
