"""The compiled follow step against the numpy reference it replaces (ik, rotations)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from world.rotations import rotation_z
from world.wholebody._follow_kernel import (
    follow_arithmetic,
    follow_arithmetic_reference,
    follow_packed,
    pack_constants,
)
from world.wholebody.ik import (
    DampingParams,
    WDLSSolver,
)

LOWER = np.array([0.0, -2.62, -1.92, -1.92, -1.92])
UPPER = np.array([0.69, 0.0, 3.67, 1.22, 3.67])
VMAX = np.array([0.15, 1.0, 1.0, 1.0, 1.0])
#: position gain, speed cap, orientation gain, rotation cap, sigma_low,
#: sigma_high, period, margin (the robot file's defaults)
GAINS = np.array([5.0, 0.15, 2.0, 0.8, 0.06, 0.12, 0.01, 0.005])
#: Agreement: the same formulas, summed in another order.
RTOL, ATOL = 1e-9, 1e-12


def _case(rng: np.random.Generator, kind: str) -> dict:
    jac = rng.normal(0.0, 0.3, (6, 5))
    if kind == "singular":  # damping on, and m_cap between 0 and 1 or at 0
        jac[:, 4] = jac[:, 3] * (1.0 + 1e-5 * rng.normal())
        jac[:3] *= rng.uniform(0.05, 0.4)
    T = np.eye(4)
    T[:3, :3] = rotation_z(rng.uniform(-np.pi, np.pi))
    T[:3, 3] = rng.normal(0.0, 0.5, 3)
    R_current = Rotation.random(random_state=rng).as_matrix()
    angle = {"near_pi": np.pi - 1e-7, "tiny": 1e-9}.get(kind, rng.uniform(0.0, 0.5))
    axis = rng.normal(size=3)
    R_desired = (
        Rotation.from_rotvec(angle * axis / np.linalg.norm(axis)).as_matrix()
        @ R_current
    )
    return {
        "jac": jac,
        "executed": rng.normal(0.0, 0.5, 3),
        "planned_frame": rng.normal(0.0, 0.5, 3),
        "velocity_frame": rng.normal(0.0, 0.1, 3),
        "T_world_frame": T,
        "R_desired": R_desired,
        "R_current": R_current,
        "yaw": float(rng.uniform(-4.0, 4.0)),
        "use_base": bool(rng.integers(2)),
        "q_arm": rng.uniform(LOWER - 0.01, UPPER + 0.01),
    }


@pytest.mark.parametrize("kind", ["plain", "singular", "near_pi", "tiny"])
def test_the_compiled_step_computes_what_the_numpy_step_computed(kind: str) -> None:
    rng = np.random.default_rng(["plain", "singular", "near_pi", "tiny"].index(kind))
    solver = WDLSSolver(
        6,
        5,
        task_weights=np.array([1.0, 1.0, 1.0, 0.1, 0.1, 0.1]),
        joint_weights=np.array([2.0, 1.0, 1.0, 1.0, 1.0]),
        damping=DampingParams(lambda_max=0.04, epsilon=0.04),
    )
    damped = capped = 0
    for _ in range(300):
        case = _case(rng, kind)
        step: tuple[Any, ...] = (
            case["jac"],
            case["executed"],
            case["planned_frame"],
            case["velocity_frame"],
            case["T_world_frame"],
            case["R_desired"],
            case["R_current"],
            case["yaw"],
            case["use_base"],
            case["q_arm"],
            LOWER,
            UPPER,
            VMAX,
            GAINS,
        )
        got = follow_arithmetic(*step, *solver.kernel_arguments)
        want = follow_arithmetic_reference(*step, solver)
        for g, w in zip(got, want, strict=True):
            np.testing.assert_allclose(g, w, rtol=RTOL, atol=ATOL)
        damped += solver.solve(case["jac"], np.ones(6)).damping > 0.0
        capped += bool(np.any(want[0] != want[1]))
    if kind == "singular":
        assert damped > 100  # the damped branch was compared
    assert capped > 10  # and the limits acted


@pytest.mark.parametrize("kind", ["plain", "singular"])
def test_the_packed_step_is_the_step_on_separate_arrays(kind: str) -> None:
    """The executor's call: the fixed arrays packed, read back as views, bit for bit."""
    rng = np.random.default_rng(11)
    solver = WDLSSolver(
        6,
        5,
        task_weights=np.array([1.0, 1.0, 1.0, 0.1, 0.1, 0.1]),
        joint_weights=np.array([2.0, 1.0, 1.0, 1.0, 1.0]),
        damping=DampingParams(lambda_max=0.04, epsilon=0.04),
    )
    scale, sx, sq_inv, lambda_max2, epsilon = solver.kernel_arguments
    constants = pack_constants(LOWER, UPPER, VMAX, GAINS, scale, sx, sq_inv)
    keys = ("jac", "executed", "planned_frame", "velocity_frame", "T_world_frame")
    keys += ("R_desired", "R_current", "yaw", "use_base", "q_arm")
    for _ in range(200):
        case = _case(rng, kind)
        step = tuple(case[k] for k in keys)
        want = follow_arithmetic(
            *step, LOWER, UPPER, VMAX, GAINS, *solver.kernel_arguments
        )
        got = follow_packed(*step, constants, lambda_max2, epsilon)
        for g, w in zip(got, want, strict=True):
            assert np.array_equal(g, w)
