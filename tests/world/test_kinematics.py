"""HSRKinematics: FK against the facts, agreement with MuJoCo, Jacobians."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
import pytest

from world import HSRB_MJCF, HSRKinematics, UnknownNameError
from world.robot.names import (
    ARM_JOINTS,
    BASE_JOINTS,
    CAMERA_BODY,
    FT_SITE,
    GRASP_SITE,
    PALM_BODY,
)

FK_POS_TOL_M = 1e-3  # the issue's tolerance against the facts' fk_checks
FK_QUAT_TOL = 1e-3  # same, per quaternion component (facts rounded to 4 digits)
AGREE_TOL = 1e-9  # MuJoCo and Pinocchio read the same numbers: rounding only
FD_STEP = 1e-6  # finite-difference step [m or rad]
FD_TOL = 1e-5  # central differences: O(step^2) truncation plus rounding
N_RANDOM = 100  # random configurations (the issue asks for 100)


def _quat_close(a: np.ndarray, b: np.ndarray) -> float:
    return float(min(np.abs(a - b).max(), np.abs(a + b).max()))


def _pin_quat(T: np.ndarray) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, T[:3, :3].flatten())
    return q


def test_fk_matches_every_fact(kin: HSRKinematics, facts: Any) -> None:
    model = mujoco.MjModel.from_xml_path(str(HSRB_MJCF))
    data = mujoco.MjData(model)
    for check in facts["fk_checks"]:
        q = kin.configuration(check["q"])
        data.qpos[:] = 0
        for name, value in check["q"].items():
            data.qpos[model.joint(name).qposadr[0]] = value
        data.qpos[model.joint("torso_lift_joint").qposadr[0]] = 0.5 * check["q"].get(
            "arm_lift_joint", 0.0
        )
        mujoco.mj_kinematics(model, data)
        for frame in ("hand_palm_link", "head_rgbd_sensor_link"):
            if frame not in check:
                continue
            expected = check[frame]
            T = kin.frame_pose(frame, q)
            body = model.body(frame).id
            for pos, quat in (
                (T[:3, 3], _pin_quat(T)),
                (data.xpos[body], data.xquat[body]),
            ):
                np.testing.assert_allclose(pos, expected["pos"], atol=FK_POS_TOL_M)
                if "quat" in expected:
                    assert _quat_close(quat, np.array(expected["quat"])) < FK_QUAT_TOL


def _random_positions(
    kin: HSRKinematics, model: mujoco.MjModel, rng: np.random.Generator
) -> dict[str, float]:
    out = {}
    for name in kin.joint_names:
        j = model.joint(name).id
        low, high = model.jnt_range[j] if model.jnt_limited[j] else (-3.0, 3.0)
        out[name] = float(rng.uniform(low, high))
    return out


def test_mujoco_and_pinocchio_agree_on_random_configurations(
    kin: HSRKinematics,
) -> None:
    model = mujoco.MjModel.from_xml_path(str(HSRB_MJCF))
    data = mujoco.MjData(model)
    rng = np.random.default_rng(0)
    worst = 0.0
    for _ in range(N_RANDOM):
        positions = _random_positions(kin, model, rng)
        q = kin.configuration(positions)
        data.qpos[:] = 0
        for name, value in positions.items():
            data.qpos[model.joint(name).qposadr[0]] = value
        data.qpos[model.joint("torso_lift_joint").qposadr[0]] = (
            0.5 * positions["arm_lift_joint"]
        )
        mujoco.mj_kinematics(model, data)
        frames = [
            (
                PALM_BODY,
                data.xpos[model.body(PALM_BODY).id],
                data.xmat[model.body(PALM_BODY).id],
            ),
            (
                CAMERA_BODY,
                data.xpos[model.body(CAMERA_BODY).id],
                data.xmat[model.body(CAMERA_BODY).id],
            ),
            (GRASP_SITE, data.site(GRASP_SITE).xpos, data.site(GRASP_SITE).xmat),
            (FT_SITE, data.site(FT_SITE).xpos, data.site(FT_SITE).xmat),
        ]
        for name, pos, mat in frames:
            T = kin.frame_pose(name, q)
            worst = max(
                worst,
                np.abs(T[:3, 3] - pos).max(),
                np.abs(T[:3, :3] - mat.reshape(3, 3)).max(),
            )
    assert worst < AGREE_TOL


def test_camera_alias_is_the_optical_frame(kin: HSRKinematics) -> None:
    q = kin.configuration({})
    np.testing.assert_array_equal(
        kin.frame_pose("head_rgbd_sensor", q), kin.frame_pose(CAMERA_BODY, q)
    )


def test_configuration_applies_the_torso_mimic(kin: HSRKinematics) -> None:
    low = kin.frame_pose(CAMERA_BODY, kin.configuration({"arm_lift_joint": 0.0}))
    high = kin.frame_pose(CAMERA_BODY, kin.configuration({"arm_lift_joint": 0.4}))
    assert high[2, 3] - low[2, 3] == pytest.approx(0.2, abs=1e-12)


@pytest.mark.parametrize("frame", [GRASP_SITE, PALM_BODY, "head_rgbd_sensor"])
def test_jacobian_matches_finite_differences(kin: HSRKinematics, frame: str) -> None:
    rng = np.random.default_rng(1)
    joints = [*BASE_JOINTS, *ARM_JOINTS, "head_pan_joint", "head_tilt_joint"]
    positions = {j: float(rng.uniform(-0.5, 0.0)) for j in joints}
    positions["arm_lift_joint"] = 0.3
    J = kin.frame_jacobian(frame, kin.configuration(positions), joints)
    for col, name in enumerate(joints):
        plus, minus = dict(positions), dict(positions)
        plus[name] += FD_STEP
        minus[name] -= FD_STEP
        Tp = kin.frame_pose(frame, kin.configuration(plus))
        Tm = kin.frame_pose(frame, kin.configuration(minus))
        v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * FD_STEP)
        dR = (Tp[:3, :3] - Tm[:3, :3]) / (2 * FD_STEP) @ Tp[:3, :3].T
        w = np.array([dR[2, 1], dR[0, 2], dR[1, 0]])
        np.testing.assert_allclose(
            J[:3, col], v, atol=FD_TOL, err_msg=f"{frame} {name} linear"
        )
        np.testing.assert_allclose(
            J[3:, col], w, atol=FD_TOL, err_msg=f"{frame} {name} angular"
        )


def test_lift_column_of_the_camera_includes_the_torso(kin: HSRKinematics) -> None:
    J = kin.frame_jacobian(
        "head_rgbd_sensor", kin.configuration({}), ["arm_lift_joint"]
    )
    np.testing.assert_allclose(J[:, 0], [0, 0, 0.5, 0, 0, 0], atol=1e-12)


def test_unknown_names_list_the_choices(kin: HSRKinematics) -> None:
    with pytest.raises(UnknownNameError, match="grasp_point"):
        kin.frame_id("no_such_frame")
    with pytest.raises(UnknownNameError, match="arm_lift_joint"):
        kin.configuration({"torso_lift_joint": 0.1})


def test_the_vector_paths_give_the_same_numbers(kin: HSRKinematics) -> None:
    # The control loop's configuration_vector and placement must give exactly
    # what configuration and frame_pose give.
    rng = np.random.default_rng(3)
    for _ in range(20):
        values = rng.uniform(-0.5, 0.5, len(kin.joint_names))
        q = kin.configuration(dict(zip(kin.joint_names, values.tolist(), strict=True)))
        assert np.array_equal(kin.configuration_vector(values), q)
        assert np.array_equal(
            kin.placement(GRASP_SITE, q), kin.frame_pose(GRASP_SITE, q)
        )
    with pytest.raises(ValueError, match="positions"):
        kin.configuration_vector(np.zeros(3))
