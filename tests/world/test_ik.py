"""WDLS differential IK and the m_cap split on known Jacobians."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from world.wholebody.ik import (
    DampingParams,
    capability,
    limit_joint_velocities,
    split_velocity,
    wdls,
)

EXACT_TOL = 1e-9  # well-conditioned, undamped solutions are exact up to rounding

NO_DAMPING = DampingParams(lambda_max=0.0, epsilon=1e-3)


def test_square_jacobian_is_inverted() -> None:
    rng = np.random.default_rng(0)
    jac = rng.normal(size=(3, 3)) + 3 * np.eye(3)
    xd = rng.normal(size=3)
    sol = wdls(jac, xd, damping=NO_DAMPING)
    np.testing.assert_allclose(jac @ sol.qd, xd, atol=EXACT_TOL)
    assert sol.damping == 0.0


def test_redundant_unweighted_is_minimum_norm() -> None:
    rng = np.random.default_rng(1)
    jac = rng.normal(size=(3, 5))
    xd = rng.normal(size=3)
    sol = wdls(jac, xd, damping=NO_DAMPING)
    np.testing.assert_allclose(sol.qd, np.linalg.pinv(jac) @ xd, atol=EXACT_TOL)


def test_joint_weights_shift_motion_to_light_joints() -> None:
    jac = np.array([[1.0, 1.0]])  # two joints that do the same thing
    sol = wdls(
        jac, np.array([1.0]), joint_weights=np.array([1.0, 9.0]), damping=NO_DAMPING
    )
    np.testing.assert_allclose(jac @ sol.qd, [1.0], atol=EXACT_TOL)
    assert sol.qd[0] == pytest.approx(9 * sol.qd[1])


def test_task_weights_prefer_heavy_rows_when_infeasible() -> None:
    jac = np.array([[1.0], [1.0]])  # one joint, two conflicting rows
    xd = np.array([1.0, 0.0])
    sol = wdls(jac, xd, task_weights=np.array([1.0, 0.25]), damping=NO_DAMPING)
    assert sol.qd[0] == pytest.approx(1.0 / 1.25)  # weighted mean of 1 and 0


def test_damping_grows_near_singularity_and_bounds_velocity() -> None:
    params = DampingParams(lambda_max=0.1, epsilon=0.1)
    far = wdls(np.diag([1.0, 0.5]), np.array([0.0, 1.0]), damping=params)
    near = wdls(np.diag([1.0, 1e-4]), np.array([0.0, 1.0]), damping=params)
    assert far.damping == 0.0
    assert near.damping == pytest.approx(0.1, rel=1e-3)
    assert near.sigma_min == pytest.approx(1e-4)
    # Undamped this would be 1e4; damped it stays below 1 / (2 lambda).
    assert abs(near.qd[1]) <= 1.0 / (2 * 0.1) + EXACT_TOL


@settings(max_examples=50, deadline=None)
@given(arrays(np.float64, (3, 5), elements=st.floats(-2, 2)), st.floats(0.01, 1.0))
def test_damped_solution_never_exceeds_bound(jac: np.ndarray, lam: float) -> None:
    xd = np.array([1.0, -0.5, 0.2])
    sol = wdls(jac, xd, damping=DampingParams(lambda_max=lam, epsilon=10.0))
    # For each singular direction s / (s^2 + l^2) <= 1 / (2 l).
    assert np.linalg.norm(sol.qd) <= np.linalg.norm(xd) / (2 * sol.damping) + 1e-9


def test_bad_shapes_and_weights_are_rejected() -> None:
    with pytest.raises(ValueError, match="shape"):
        wdls(np.eye(3), np.ones(2))
    with pytest.raises(ValueError, match="positive"):
        wdls(np.eye(2), np.ones(2), joint_weights=np.array([1.0, 0.0]))


def test_joint_velocity_limits_keep_direction_and_range() -> None:
    qd = limit_joint_velocities(
        np.array([2.0, 1.0]),
        np.array([0.0, 0.0]),
        lower=np.array([-1.0, -1.0]),
        upper=np.array([1.0, 1.0]),
        velocity_limit=np.array([1.0, 1.0]),
        dt_s=0.01,
    )
    np.testing.assert_allclose(qd, [1.0, 0.5])
    at_limit = limit_joint_velocities(
        np.array([1.0, -1.0]),
        np.array([0.999, 0.0]),
        lower=np.array([-1.0, -1.0]),
        upper=np.array([1.0, 1.0]),
        velocity_limit=np.array([2.0, 2.0]),
        dt_s=0.01,
    )
    assert 0.999 + at_limit[0] * 0.01 <= 1.0 + EXACT_TOL
    assert at_limit[1] == -1.0


@given(st.floats(-1.0, 2.0), st.floats(0.0, 0.5), st.floats(0.01, 0.5))
def test_capability_is_clamped(sigma: float, low: float, width: float) -> None:
    m_cap = capability(sigma, low, low + width)
    assert 0.0 <= m_cap <= 1.0
    if sigma <= low:
        assert m_cap == 0.0
    if sigma >= low + width:
        assert m_cap == 1.0


def test_capability_is_linear_between_thresholds() -> None:
    assert capability(0.095, 0.07, 0.12) == pytest.approx(0.5)
    with pytest.raises(ValueError):
        capability(0.1, 0.12, 0.07)


def test_split_sums_to_velocity_and_keeps_z_on_arm() -> None:
    v = np.array([0.05, -0.02, 0.03])
    v_arm, v_base = split_velocity(v, 0.25)
    np.testing.assert_allclose(v_arm + v_base, v)
    np.testing.assert_allclose(v_base, [0.75 * 0.05, 0.75 * -0.02, 0.0])
    np.testing.assert_allclose(split_velocity(v, 1.0)[1], 0.0)


@settings(max_examples=200, deadline=None)
@given(
    arrays(np.float64, 5, elements=st.floats(-3.0, 3.0)),
    arrays(np.float64, 5, elements=st.floats(-2.0, 2.0)),
    st.floats(0.0, 0.05),
)
def test_joint_velocity_limits_are_bitwise_the_array_expression(
    qd: np.ndarray, q: np.ndarray, margin: float
) -> None:
    # The loop in plain floats must compute exactly what the numpy expression it
    # replaced computes (the same trial gives the same record).
    lower = np.array([0.0, -2.6, -1.9, -1.9, -1.9])
    upper = np.array([0.69, 0.0, 3.6, 1.2, 3.6])
    vmax = np.array([0.15, 1.0, 1.0, 1.0, 1.0])
    ratio = np.max(np.abs(qd) / vmax)
    scaled = qd / ratio if ratio > 1.0 else qd
    expected = np.clip(
        scaled,
        np.minimum((lower + margin - q) / 0.01, 0.0),
        np.maximum((upper - margin - q) / 0.01, 0.0),
    )
    got = limit_joint_velocities(
        qd, q, lower=lower, upper=upper, velocity_limit=vmax, dt_s=0.01, margin=margin
    )
    assert np.array_equal(got, expected)
