"""The compiled serial chain against Pinocchio's pose and Jacobian of the same frame."""

from __future__ import annotations

import numpy as np
import pytest

from world.robot.chain import SerialChain
from world.robot.kinematics import HSRKinematics
from world.robot.names import ARM_JOINTS, BASE_JOINTS, GRASP_SITE


@pytest.fixture(scope="module")
def kinematics() -> HSRKinematics:
    return HSRKinematics()


def _random_values(kin: HSRKinematics, rng: np.random.Generator) -> np.ndarray:
    values = rng.uniform(-2.0, 2.0, len(kin.joint_names))
    values[kin.joint_names.index(ARM_JOINTS[0])] = rng.uniform(0.0, 0.69)
    values[kin.joint_names.index("hand_motor_joint")] = rng.uniform(-0.5, 1.2)
    return values


@pytest.mark.parametrize(
    ("frame", "joints"),
    [
        (GRASP_SITE, ARM_JOINTS),
        ("wrist_ft_sensor_frame", ARM_JOINTS),
        # The camera hangs on the torso, which follows the lift at half its travel.
        ("head_rgbd_sensor", (*ARM_JOINTS, "head_pan_joint", "head_tilt_joint")),
        ("hand_palm_link", (*BASE_JOINTS, *ARM_JOINTS)),
    ],
)
def test_the_chain_gives_pinocchios_pose_and_jacobian(
    kinematics: HSRKinematics, frame: str, joints: tuple[str, ...]
) -> None:
    chain = SerialChain(kinematics, frame, joints)
    rng = np.random.default_rng(len(frame))
    for _ in range(300):
        values = _random_values(kinematics, rng)
        q = kinematics.configuration_vector(values)
        T_want, J_want = kinematics.pose_and_jacobian(frame, q, joints)
        T, J = chain.pose_and_jacobian(values)
        np.testing.assert_allclose(T, T_want, rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(J, J_want, rtol=0.0, atol=1e-12)


@pytest.mark.parametrize(
    ("frame", "joints"),
    [(GRASP_SITE, ARM_JOINTS), ("hand_palm_link", (*BASE_JOINTS, *ARM_JOINTS))],
)
def test_the_packed_chain_is_the_chain_on_separate_arrays(
    kinematics: HSRKinematics, frame: str, joints: tuple[str, ...]
) -> None:
    """The control loop's call (the chain in two arrays) gives the same bits."""
    from world.robot._chain_kernel import pose_and_jacobian

    chain = SerialChain(kinematics, frame, joints)
    rng = np.random.default_rng(3)
    for _ in range(300):
        values = _random_values(kinematics, rng)
        T, J = chain.pose_and_jacobian(values)
        T_want, J_want = pose_and_jacobian(values, *chain.kernel_arguments, len(joints))
        assert np.array_equal(T, T_want)
        assert np.array_equal(J, J_want)


def test_a_frame_on_a_finger_is_refused(kinematics: HSRKinematics) -> None:
    with pytest.raises(ValueError, match="follows no independent joint linearly"):
        SerialChain(kinematics, "hand_l_distal_link")
