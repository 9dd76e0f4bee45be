"""DMP learning and rollout: the properties the issue asks for, named tolerances."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from primitives import DMP, InvalidArgumentError, LearningOptions, UnknownNameError
from tests.primitives.conftest import Demo, smooth_demo

#: The issue's bound: RMSE of the reproduction relative to each dimension's range
#: (ridge regression over 50 basis functions measures ~3e-6 here).
IMITATION_TOL = 1e-5
#: The paper's per-basis regression blurs neighbouring functions: ~5e-3 measured.
LWR_TOL = 2e-2
#: Distance to the goal four durations after the start [units of the dimension]:
#: the forcing term fades with the phase, 1e-8 by then (times weights of order
#: 1-100), and the critically damped spring has settled.
GOAL_TOL = 1e-6
#: How long the rollout runs before the goal is checked, in durations.
SETTLE_DURATIONS = 4.0
#: Identities that hold exactly for the linear system, up to rounding.
EXACT_TOL = 1e-9
#: Rollout against an adaptive DOP853 reference (rtol 1e-12), relative to the
#: range: the cubic-hold discretisation at dt = 10 ms errs by ~1e-9.
INTEGRATION_TOL = 1e-7

FORMULATIONS = ("hoffmann", "ijspeert")


@pytest.fixture(scope="module", params=FORMULATIONS)
def learned(request: pytest.FixtureRequest, demo: Demo, dims: tuple[str, ...]) -> DMP:
    return DMP.learn(demo.t, demo.y, n_basis=50, formulation=request.param, dims=dims)


def _relative_rmse(a: np.ndarray, b: np.ndarray, ref: np.ndarray) -> np.ndarray:
    return np.sqrt(np.mean((a - b) ** 2, axis=0)) / np.ptp(ref, axis=0)


def test_reproduces_smooth_demonstration(learned: DMP, demo: Demo) -> None:
    dt = float(demo.t[1] - demo.t[0])
    rollout = learned.rollout(dt=dt)
    assert rollout.n_steps == demo.t.size
    assert np.all(_relative_rmse(rollout.y, demo.y, demo.y) < IMITATION_TOL)


def test_paper_regression_is_coarser(demo: Demo) -> None:
    lwr = DMP.learn(demo.t, demo.y, learning=LearningOptions(regression="lwr"))
    ridge = DMP.learn(demo.t, demo.y)
    dt = float(demo.t[1] - demo.t[0])
    lwr_error = _relative_rmse(lwr.rollout(dt=dt).y, demo.y, demo.y).max()
    ridge_error = _relative_rmse(ridge.rollout(dt=dt).y, demo.y, demo.y).max()
    assert lwr_error < LWR_TOL
    assert ridge_error < lwr_error / 100


def test_parameters_are_stored(learned: DMP) -> None:
    assert learned.n_basis == 50
    assert learned.learning is not None and learned.learning.regression == "ridge"
    assert learned.beta_y == learned.alpha_y / 4


@settings(max_examples=25, deadline=None)
@given(
    offset=st.lists(st.floats(-0.5, 0.5), min_size=6, max_size=6),
    shift=st.lists(st.floats(-0.5, 0.5), min_size=6, max_size=6),
)
def test_converges_to_any_goal(offset: list[float], shift: list[float]) -> None:
    for dmp in _both():
        start = dmp.start + np.array(offset)
        goal = dmp.goal + np.array(shift)
        rollout = dmp.rollout(start, goal, horizon_s=SETTLE_DURATIONS * dmp.duration_s)
        assert np.all(np.abs(rollout.y[-1] - goal) < GOAL_TOL)
        assert np.allclose(rollout.y[0], start) and np.all(rollout.yd[0] == 0.0)


_CACHE: dict[str, DMP] = {}


def _both() -> list[DMP]:
    if not _CACHE:
        d = smooth_demo(n=300)
        for f in FORMULATIONS:
            _CACHE[f] = DMP.learn(d.t, d.y, formulation=f)
    return [_CACHE[f] for f in FORMULATIONS]


@settings(max_examples=25, deadline=None)
@given(
    start_shift=st.lists(st.floats(-0.3, 0.3), min_size=6, max_size=6),
    goal_shift=st.lists(st.floats(-0.3, 0.3), min_size=6, max_size=6),
)
def test_new_start_and_goal_generalise(
    start_shift: list[float], goal_shift: list[float]
) -> None:
    """Hoffmann adds the demonstrated shape; Ijspeert scales it by (g - y0)."""
    hoffmann, ijspeert = _both()
    dy0, dg = np.array(start_shift), np.array(goal_shift)
    # The spring's own transition from 0 to 1, without forcing.
    spring = _transition(hoffmann)
    base = hoffmann.rollout()
    moved = hoffmann.rollout(hoffmann.start + dy0, hoffmann.goal + dg)
    expected = base.y + dy0 * (1 - spring)[:, None] + dg * spring[:, None]
    assert np.max(np.abs(moved.y - expected)) < EXACT_TOL

    base = ijspeert.rollout()
    start, goal = ijspeert.start + dy0, ijspeert.goal + dg
    if np.min(np.abs(goal - start)) < 1e-3:
        return  # normalising by ~0 says nothing
    moved = ijspeert.rollout(start, goal)
    normalised = (base.y - ijspeert.start) / (ijspeert.goal - ijspeert.start)
    assert np.max(np.abs((moved.y - start) / (goal - start) - normalised)) < 1e-7


def _transition(dmp: DMP) -> np.ndarray:
    unforced = DMP(
        dims=dmp.dims,
        frame=dmp.frame,
        formulation="hoffmann",
        alpha_x=dmp.alpha_x,
        alpha_y=dmp.alpha_y,
        beta_y=dmp.beta_y,
        basis=dmp.basis,
        weights=np.zeros_like(dmp.weights),
        start=np.zeros(dmp.n_dims),
        goal=np.ones(dmp.n_dims),
        duration_s=dmp.duration_s,
    )
    return unforced.rollout().y[:, 0]


def test_double_duration_stretches_in_time(learned: DMP) -> None:
    normal = learned.rollout(dt=0.01)
    slow = learned.rollout(duration=2 * learned.duration_s, dt=0.02)
    assert slow.n_steps == normal.n_steps
    assert np.allclose(slow.t, 2 * normal.t)
    assert np.max(np.abs(slow.y - normal.y)) < EXACT_TOL
    assert np.max(np.abs(slow.yd - normal.yd / 2)) < EXACT_TOL
    assert np.max(np.abs(slow.ydd - normal.ydd / 4)) < EXACT_TOL


def test_rollout_matches_adaptive_reference(learned: DMP) -> None:
    # The transformation system itself, without the end correction.
    rollout = learned.rollout(dt=0.01, end_at_goal=False)
    reference = _reference(learned, rollout.t)
    error = np.max(np.abs(rollout.y - reference), axis=0) / np.ptp(reference, axis=0)
    assert np.all(error < INTEGRATION_TOL)


def _reference(dmp: DMP, t: np.ndarray) -> np.ndarray:
    k, d, tau = dmp.stiffness, dmp.alpha_y, dmp.duration_s
    span = dmp.goal - dmp.start

    def rhs(time: float, z: np.ndarray) -> np.ndarray:
        y, v = z[: dmp.n_dims], z[dmp.n_dims :]
        x = np.exp(-dmp.alpha_x * time / tau)
        s, _ = dmp.basis.shape(np.array([x]), dmp.weights)
        if dmp.formulation == "hoffmann":
            u = k * (s[0] - span * x)
        else:
            u = span * s[0]
        return np.concatenate([v, (k * (dmp.goal - y) - d * tau * v + u) / tau**2])

    z0 = np.concatenate([dmp.start, np.zeros(dmp.n_dims)])
    solution = solve_ivp(
        rhs, (0, t[-1]), z0, method="DOP853", rtol=1e-12, atol=1e-13, t_eval=t
    )
    return np.asarray(solution.y[: dmp.n_dims].T)


def test_learns_several_demonstrations_together(demo: Demo) -> None:
    slow = smooth_demo(n=700, duration_s=7.5)
    dmp = DMP.learn([demo.t, slow.t], [demo.y, slow.y])
    assert dmp.duration_s == pytest.approx(6.25)
    for d in (demo, slow):
        duration = float(d.t[-1])
        rollout = dmp.rollout(duration=duration, dt=float(d.t[1] - d.t[0]))
        assert np.all(_relative_rmse(rollout.y, d.y, d.y) < IMITATION_TOL)


def test_subset_moves_as_the_whole(learned: DMP) -> None:
    position = learned.subset(("z", "x", "y"))
    assert position.dims == ("z", "x", "y")
    whole = learned.rollout()
    part = position.rollout()
    assert np.array_equal(part.y, whole.y[:, [2, 0, 1]])
    with pytest.raises(UnknownNameError) as info:
        learned.subset(("x", "w"))
    assert info.value.available == learned.dims


def test_invalid_arguments_raise(learned: DMP) -> None:
    with pytest.raises(InvalidArgumentError):
        learned.rollout(start=np.zeros(3))
    with pytest.raises(InvalidArgumentError):
        learned.rollout(duration=0.0)
    with pytest.raises(InvalidArgumentError):
        learned.rollout(dt=-0.01)
    with pytest.raises(InvalidArgumentError):
        DMP.learn(np.linspace(0, 1, 5), np.zeros((5, 2)))
    with pytest.raises(InvalidArgumentError):
        DMP.learn(np.linspace(0, 1, 50), np.zeros((49, 2)))


def test_arrays_are_read_only(learned: DMP) -> None:
    with pytest.raises(ValueError, match="read-only"):
        learned.weights[0, 0] = 1.0
    rollout = learned.rollout()
    with pytest.raises(ValueError, match="read-only"):
        rollout.y[0, 0] = 1.0


def test_paper_settings_are_available_and_coarser(demo: Demo) -> None:
    """The authors' alpha_x = 1, width rule, 150 functions and LWR still work."""
    from primitives import PAPER_ALPHA_X

    paper = DMP.learn(
        demo.t,
        demo.y,
        n_basis=150,
        alpha_x=PAPER_ALPHA_X,
        width_rule="paper",
        learning=LearningOptions(regression="lwr", n_samples=100),
    )
    assert paper.alpha_x == 1.0 and paper.n_basis == 150
    dt = float(demo.t[1] - demo.t[0])
    error = _relative_rmse(paper.rollout(dt=dt).y, demo.y, demo.y).max()
    # Per-basis regression over 100 resampled points: 3.6e-3 measured.
    assert IMITATION_TOL < error < LWR_TOL
    widths = DMP.learn(demo.t, demo.y, width_rule="paper")
    widths_error = _relative_rmse(widths.rollout(dt=dt).y, demo.y, demo.y).max()
    # The paper's widths with a phase ending at 0.01: 6.9e-4 measured.
    assert widths_error > 10 * IMITATION_TOL
