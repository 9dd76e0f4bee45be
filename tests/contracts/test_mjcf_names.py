"""Every MJCF element that code may look up is named, and the names are unique.

Code refers to joints, bodies and frames by name, never by index (STYLE principle
12), so an unnamed or duplicated element is a bug waiting for a lookup. Checked on
the robot alone (world/assets/hsrb/hsrb.xml) and on every scene built with it.
"""

from __future__ import annotations

import mujoco
import pytest

from world import (
    ARM_JOINTS,
    BASE_JOINTS,
    CAMERA_NAME,
    GRASP_SITE,
    GRIPPER_JOINT,
    HEAD_JOINTS,
    HSRB_MJCF,
    PALM_BODY,
    Sim,
    available_scenes,
)

#: The element kinds that matter: (kind, count attribute, object type).
KINDS = (
    ("body", "nbody", mujoco.mjtObj.mjOBJ_BODY),
    ("joint", "njnt", mujoco.mjtObj.mjOBJ_JOINT),
    ("geom", "ngeom", mujoco.mjtObj.mjOBJ_GEOM),
    ("site", "nsite", mujoco.mjtObj.mjOBJ_SITE),
    ("actuator", "nu", mujoco.mjtObj.mjOBJ_ACTUATOR),
    ("sensor", "nsensor", mujoco.mjtObj.mjOBJ_SENSOR),
    ("camera", "ncam", mujoco.mjtObj.mjOBJ_CAMERA),
)


def _names(model: mujoco.MjModel, count: str, obj: mujoco.mjtObj) -> list[str]:
    return [
        mujoco.mj_id2name(model, obj, i) or "" for i in range(getattr(model, count))
    ]


def _assert_named(model: mujoco.MjModel, where: str) -> None:
    for kind, count, obj in KINDS:
        names = _names(model, count, obj)
        unnamed = [i for i, n in enumerate(names) if not n]
        assert not unnamed, f"{where}: {kind}s {unnamed} have no name"
        duplicates = sorted({n for n in names if names.count(n) > 1})
        assert not duplicates, f"{where}: {kind} names used twice: {duplicates}"


@pytest.fixture(scope="module")
def robot() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(HSRB_MJCF))


def test_robot_elements_are_named(robot: mujoco.MjModel) -> None:
    _assert_named(robot, "hsrb.xml")
    for kind, count, _obj in KINDS:
        if kind not in ("sensor", "camera"):
            assert getattr(robot, count) > 0, f"hsrb.xml has no {kind}"


def test_the_names_code_uses_exist(robot: mujoco.MjModel) -> None:
    joints = set(_names(robot, "njnt", mujoco.mjtObj.mjOBJ_JOINT))
    for joint in (*BASE_JOINTS, *ARM_JOINTS, *HEAD_JOINTS, GRIPPER_JOINT):
        assert joint in joints, joint
    assert PALM_BODY in _names(robot, "nbody", mujoco.mjtObj.mjOBJ_BODY)
    assert GRASP_SITE in _names(robot, "nsite", mujoco.mjtObj.mjOBJ_SITE)
    assert CAMERA_NAME in _names(robot, "ncam", mujoco.mjtObj.mjOBJ_CAMERA)


@pytest.mark.parametrize("scene", available_scenes())
def test_scene_elements_are_named(scene: str) -> None:
    sim = Sim.load(scene, "noodle_box")
    _assert_named(sim.model, f"scene {scene}")
