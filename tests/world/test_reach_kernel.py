"""The compiled step of the reach search against the numpy reference it replaces."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from world.robot.kinematics import HSRKinematics
from world.rotations import rotation_error
from world.wholebody._reach_kernel import reach_step
from world.wholebody.ik import DampingParams, WDLSSolver
from world.wholebody.reach import ReachCheck

#: The HSR's arm limits (the robot file's, rounded), for the search.
LIMITS = {
    "arm_lift_joint": (0.0, 0.69),
    "arm_flex_joint": (-2.62, 0.0),
    "arm_roll_joint": (-1.92, 3.67),
    "wrist_flex_joint": (-1.92, 1.22),
    "wrist_roll_joint": (-1.92, 3.67),
}


@pytest.mark.parametrize("kind", ["plain", "singular", "limits", "no_orientation"])
def test_one_step_agrees_with_the_numpy_formulas(kind: str) -> None:
    rng = np.random.default_rng({"plain": 1, "singular": 2, "limits": 3}.get(kind, 4))
    solver = WDLSSolver(
        6,
        5,
        task_weights=np.array([1.0, 1.0, 1.0, 0.1, 0.1, 0.1]),
        damping=DampingParams(lambda_max=0.05, epsilon=0.05),
    )
    for _ in range(50):
        jac = rng.normal(0.0, 0.3, (6, 5))
        if kind == "singular":  # the damping on
            jac[:, 4] = jac[:, 3] * (1.0 + 1e-6 * rng.normal())
        values = rng.uniform(-1.0, 1.0, 9)
        at = np.array([2, 3, 4, 6, 7])
        lower = np.array([-np.inf, -2.0, -1.0, -0.5, -np.inf])
        upper = np.array([np.inf, 0.5, 1.0, 0.5, np.inf])
        if kind == "limits":  # big steps into the limits
            jac *= 0.05
        rotation = Rotation.random(random_state=rng).as_matrix()
        hold = kind != "no_orientation"
        orientation = Rotation.random(random_state=rng).as_matrix()
        delta = rng.normal(0.0, 0.2, 3)
        rot = rotation_error(orientation, rotation) if hold else np.zeros(3)
        qd = solver.solve(jac, np.concatenate([delta, rot])).qd
        want = values.copy()
        for i, k in enumerate(at):
            want[k] = min(upper[i], max(lower[i], values[k] + 0.5 * qd[i]))
        got = values.copy()
        reach_step(
            got,
            at,
            lower,
            upper,
            rotation,
            jac,
            delta,
            orientation,
            hold,
            *solver.kernel_arguments,
            0.5,
        )
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("use_base", [False, True])
def test_a_search_agrees_with_the_numpy_search(use_base: bool) -> None:
    kin = HSRKinematics()
    reach = ReachCheck(kin, LIMITS)
    rng = np.random.default_rng(7)
    down = Rotation.from_euler("y", 60, degrees=True).as_matrix()
    reached = 0
    for _ in range(12):
        start = {
            "arm_lift_joint": rng.uniform(0.0, 0.6),
            "arm_flex_joint": rng.uniform(-2.4, -0.2),
            "wrist_flex_joint": rng.uniform(-1.6, 0.8),
        }
        goal = np.array(
            [rng.uniform(0.3, 0.8), rng.uniform(-0.3, 0.3), rng.uniform(0.4, 1.0)]
        )
        for orientation in (None, down):
            kwargs = {
                "orientation_world": orientation,
                "use_base": use_base,
                "tolerance_m": 0.01,
            }
            got = reach._search(start, goal, **kwargs)
            want = reach.search_reference(start, goal, **kwargs)
            assert got.reachable == want.reachable
            reached += got.reachable
            if not got.reachable:
                # Out of reach the iteration does not settle: after 200 steps
                # near a singularity rounding has grown; both stay far off.
                assert min(got.error_m, want.error_m) > 0.01
                continue
            assert got.error_m == pytest.approx(want.error_m, abs=1e-6)
            for name, value in want.positions.items():
                assert got.positions[name] == pytest.approx(value, abs=1e-6), name
    assert 0 < reached < 24  # both outcomes were compared
