"""hsrb.xml: loads in MuJoCo and Pinocchio, matches the facts, collides sensibly."""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from world import HSRB_MJCF, load_robot_spec
from world.robot.names import (
    ARM_JOINTS,
    CAMERA_NAME,
    GRASP_SITE,
    GRIPPER_JOINT,
    PALM_BODY,
)

LIMIT_TOL = 1e-9  # limits are copied digit for digit
MASS_TOL_KG = 1e-6  # masses are copied digit for digit
FOCAL_TOL_PX = 1e-6  # fovy is written with 17 digits
PAD_GAP_TOL_M = 2e-4  # pad faces sit on the fingertip frames to 0.2 mm
#: arm_flex_link ixx: the facts' 7.528 is a typo, the model uses 0.007528.
ARM_FLEX_IXX = 0.007528


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(HSRB_MJCF))


def _set(model: mujoco.MjModel, data: mujoco.MjData, q: dict[str, float]) -> None:
    for name, value in q.items():
        data.qpos[model.joint(name).qposadr[0]] = value
    hand = data.qpos[model.joint(GRIPPER_JOINT).qposadr[0]]
    for side in ("l", "r"):
        data.qpos[model.joint(f"hand_{side}_proximal_joint").qposadr[0]] = hand
        data.qpos[model.joint(f"hand_{side}_distal_joint").qposadr[0]] = -hand - 0.087
    lift = data.qpos[model.joint("arm_lift_joint").qposadr[0]]
    data.qpos[model.joint("torso_lift_joint").qposadr[0]] = 0.5 * lift


def test_pinocchio_loads_the_same_file() -> None:
    pm = pin.buildModelFromMJCF(str(HSRB_MJCF))
    names = {f.name for f in pm.frames}
    assert {PALM_BODY, GRASP_SITE, "head_rgbd_sensor_link", *ARM_JOINTS} <= names


def test_every_element_is_named(model: mujoco.MjModel) -> None:
    kinds = {
        mujoco.mjtObj.mjOBJ_BODY: model.nbody,
        mujoco.mjtObj.mjOBJ_JOINT: model.njnt,
        mujoco.mjtObj.mjOBJ_GEOM: model.ngeom,
        mujoco.mjtObj.mjOBJ_SITE: model.nsite,
        mujoco.mjtObj.mjOBJ_ACTUATOR: model.nu,
        mujoco.mjtObj.mjOBJ_SENSOR: model.nsensor,
        mujoco.mjtObj.mjOBJ_EQUALITY: model.neq,
        mujoco.mjtObj.mjOBJ_CAMERA: model.ncam,
    }
    for kind, count in kinds.items():
        start = 1 if kind == mujoco.mjtObj.mjOBJ_BODY else 0  # the world body
        for i in range(start, count):
            assert mujoco.mj_id2name(model, kind, i), f"unnamed {kind.name} {i}"


def test_joint_limits_match_the_facts(model: mujoco.MjModel, facts: Any) -> None:
    for name, (low, high) in facts["joint_limits"].items():
        got = model.jnt_range[model.joint(name).id]
        assert got == pytest.approx([low, high], abs=LIMIT_TOL), name


def test_link_masses_match_the_facts(model: mujoco.MjModel, facts: Any) -> None:
    for name, mass in facts["link_masses"].items():
        assert model.body_mass[model.body(name).id] == pytest.approx(
            mass, abs=MASS_TOL_KG
        )


def test_arm_flex_inertia_typo_is_fixed() -> None:
    spec = mujoco.MjSpec.from_file(str(HSRB_MJCF))
    assert spec.body("arm_flex_link").fullinertia[0] == pytest.approx(ARM_FLEX_IXX)


def test_head_camera_focal_length(model: mujoco.MjModel, facts: Any) -> None:
    cam = model.camera(CAMERA_NAME)
    focal = 0.5 * facts["camera"]["height"] / math.tan(math.radians(cam.fovy[0]) / 2)
    assert focal == pytest.approx(facts["camera"]["focal_px"], abs=FOCAL_TOL_PX)


def test_grasp_point_is_in_front_of_the_palm(model: mujoco.MjModel) -> None:
    site = model.site(GRASP_SITE)
    assert model.site_bodyid[site.id] == model.body(PALM_BODY).id
    np.testing.assert_allclose(site.pos, [0.0, 0.0, 0.065])


@pytest.mark.parametrize("q", [0.0, 0.3, 0.6, 1.0, 1.24])
def test_pad_gap_is_the_width_formula_and_pads_are_parallel(
    model: mujoco.MjModel, facts: Any, q: float
) -> None:
    data = mujoco.MjData(model)
    _set(model, data, {GRIPPER_JOINT: q})
    mujoco.mj_kinematics(model, data)
    palm = model.body(PALM_BODY).id
    R_palm = data.xmat[palm].reshape(3, 3)
    faces = []
    for side, sign in (("l", 1.0), ("r", -1.0)):
        g = model.geom(f"hand_{side}_finger_pad").id
        R = R_palm.T @ data.geom_xmat[g].reshape(3, 3)
        np.testing.assert_allclose(R[:, 1], [0.0, 1.0, 0.0], atol=1e-6)  # face normal
        centre = R_palm.T @ (data.geom_xpos[g] - data.xpos[palm])
        faces.append(centre[1] + sign * model.geom_size[g][1])
    width = 2 * 0.070 * math.sin(q) + 2 * 0.002194
    assert faces[1] - faces[0] == pytest.approx(width, abs=PAD_GAP_TOL_M)


@pytest.mark.parametrize(
    "q,width", [(0.0, 0.0044), (0.5, 0.0715), (1.0, 0.1222), (1.24, 0.1368)]
)
def test_width_formula_examples(facts: Any, q: float, width: float) -> None:
    assert facts["gripper_width_examples"][q] == width
    assert 2 * 0.070 * math.sin(q) + 2 * 0.002194 == pytest.approx(width, abs=1e-4)


@pytest.mark.parametrize(
    "config",
    ["neutral", "go", "folded", "pregrasp_dining_table", "pregrasp_coffee_table"],
)
@pytest.mark.parametrize("opening", [0.0, 1.24])
def test_no_self_contact_at_named_configurations(
    model: mujoco.MjModel, config: str, opening: float
) -> None:
    data = mujoco.MjData(model)
    q = dict(load_robot_spec().configuration(config))
    q[GRIPPER_JOINT] = opening
    _set(model, data, q)
    mujoco.mj_forward(model, data)
    pairs = [
        (model.geom(c.geom1).name, model.geom(c.geom2).name)
        for c in data.contact[: data.ncon]
        if c.dist < 0
    ]
    allowed = {("hand_l_finger_pad", "hand_r_finger_pad")}  # closed: pads touch
    assert [p for p in pairs if p not in allowed] == []


def test_actuators_are_named_after_their_joints(model: mujoco.MjModel) -> None:
    for a in range(model.nu):
        joint = model.joint(int(model.actuator_trnid[a, 0])).name
        assert model.actuator(a).name == joint
