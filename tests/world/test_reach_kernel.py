"""The compiled reach search and WDLS solve against the numpy reference they replace."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from world.robot.kinematics import HSRKinematics
from world.wholebody._follow_kernel import wdls_solve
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


@pytest.mark.parametrize("n_joints", [5, 7])
@pytest.mark.parametrize("kind", ["plain", "singular"])
def test_the_jacobi_solve_is_the_svd_solve(n_joints: int, kind: str) -> None:
    # 6x5 (the follow step), 6x7 (the reach search with the base: more joints than
    # task rows, where the smallest of the six singular values sets the damping).
    rng = np.random.default_rng(n_joints + (kind == "singular"))
    solver = WDLSSolver(
        6,
        n_joints,
        task_weights=np.array([1.0, 1.0, 1.0, 0.1, 0.1, 0.1]),
        joint_weights=rng.uniform(0.5, 2.0, n_joints),
        damping=DampingParams(lambda_max=0.05, epsilon=0.05),
    )
    damped = 0
    for _ in range(300):
        jac = rng.normal(0.0, 0.3, (6, n_joints))
        if kind == "singular":
            jac[:, 1] = jac[:, 0] * (1.0 + 1e-6 * rng.normal())
            if n_joints == 7:
                jac[:, 3] = jac[:, 2] * (1.0 + 1e-6 * rng.normal())
        task = rng.normal(0.0, 0.2, 6)
        want = solver.solve(jac, task)
        damped += want.damping > 0.0
        got = wdls_solve(jac, task, *solver.kernel_arguments)
        np.testing.assert_allclose(got, want.qd, rtol=1e-9, atol=1e-12)
    # Both branches of the damping were compared (all of them near singularity).
    assert (damped == 300) if kind == "singular" else (0 < damped < 300), damped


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
            got = reach._search(start, goal, **kwargs)  # type: ignore[arg-type]
            want = reach.search_reference(start, goal, **kwargs)  # type: ignore[arg-type]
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
