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


def test_the_broad_phase_keeps_every_pair_nearer_than_the_bound(model) -> None:
    # Random arm poses before a table, a box on it and a non-box obstacle (a
    # sphere): with ``above``, every pair nearer than its bound is there with the
    # same distance, and only pairs at or beyond it are left out.
    import coal

    kin, collision = model
    rng = np.random.default_rng(3)
    hand = _hand(kin)
    ball = box_obstacle("ball", hand + np.array([0.1, 0.0, 0.0]), np.ones(3))
    ball = type(ball)("ball", coal.Sphere(0.04), ball.rotation, ball.translation)
    left_out = 0
    for _ in range(40):
        positions = {
            "arm_lift_joint": rng.uniform(0.0, 0.6),
            "arm_flex_joint": rng.uniform(-2.4, 0.0),
            "arm_roll_joint": rng.uniform(-1.0, 1.0),
            "wrist_flex_joint": rng.uniform(-1.9, 1.2),
            "hand_motor_joint": rng.uniform(0.0, 1.2),
        }
        table = box_obstacle(
            "table", np.array([0.7, 0.0, 0.35]), np.array([0.6, 1.2, 0.05])
        )
        near = box_obstacle(
            "object", hand + rng.normal(0.0, 0.05, 3), np.array([0.06, 0.1, 0.2]),
            float(rng.uniform(-np.pi, np.pi)),
        )  # fmt: skip
        obstacles = [table, near, ball]
        bounds = {"table": 0.02, "object": rng.uniform(0.0, 0.2), "ball": 0.05}
        full = collision.clearances(positions, obstacles)
        pruned = collision.clearances(positions, obstacles, above=bounds)
        kept = {(c.geom, c.obstacle): c.distance_m for c in pruned}
        for c in full:
            if c.distance_m < bounds[c.obstacle]:
                assert kept[(c.geom, c.obstacle)] == c.distance_m
            elif (c.geom, c.obstacle) not in kept:
                left_out += 1
        assert [k for k in kept] == [
            (c.geom, c.obstacle) for c in full if (c.geom, c.obstacle) in kept
        ]
    assert left_out > 40 * 20  # most pairs are far: the broad phase did prune
