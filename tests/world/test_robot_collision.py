"""The robot's own collision geoms, posed by its kinematics, against obstacles."""

from __future__ import annotations

import numpy as np
import pytest

from world.robot.collision import RobotCollision, box_obstacle
from world.robot.kinematics import HSRKinematics
from world.robot.names import GRASP_SITE

ARM_FORWARD = {
    "arm_lift_joint": 0.3,
    "arm_flex_joint": -1.57,
    "wrist_flex_joint": -1.57,
}


@pytest.fixture(scope="module")
def model() -> tuple[HSRKinematics, RobotCollision]:
    kin = HSRKinematics()
    return kin, RobotCollision(kin)


def _hand(kin: HSRKinematics) -> np.ndarray:
    return kin.frame_pose(GRASP_SITE, kin.configuration(ARM_FORWARD))[:3, 3]


def test_every_link_of_the_arm_and_hand_has_geometry(model) -> None:
    _kin, collision = model
    for name in ("arm_roll_forearm", "wrist_roll_housing", "hand_palm", "base_disc"):
        assert name in collision.geom_names


def test_a_slab_under_the_fingertips_is_clear_and_one_through_them_is_not(
    model,
) -> None:
    kin, collision = model
    hand = _hand(kin)  # palm down, fingertips just below the grasp point
    for top, clear in ((hand[2] - 0.05, True), (hand[2] + 0.01, False)):
        slab = box_obstacle(
            "table",
            np.array([hand[0], hand[1], top - 0.015]),
            np.array([0.3, 0.3, 0.03]),
        )
        nearest = min(c.distance_m for c in collision.clearances(ARM_FORWARD, [slab]))
        assert (nearest > 0.0) is clear, (top, nearest)


def test_skipped_pairs_are_not_checked(model) -> None:
    kin, collision = model
    hand = _hand(kin)
    box = box_obstacle("object", hand, np.array([0.02, 0.02, 0.02]))
    all_pairs = collision.clearances(ARM_FORWARD, [box])
    fewer = collision.clearances(
        ARM_FORWARD, [box], skip=["hand_l_finger_pad/object", "hand_palm"]
    )
    assert len(fewer) == len(all_pairs) - 2
    expected = set(collision.geom_names) - {"hand_l_finger_pad", "hand_palm"}
    assert {c.geom for c in fewer} == expected
