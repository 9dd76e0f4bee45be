"""Online stepping: agreement with the rollout, the MotionSource contract, phase
stopping, goal changes and coupling terms."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from primitives import (
    DMP,
    DMPStepper,
    InvalidArgumentError,
    MotionNotStartedError,
    coupled_rollout,
)
from tests.primitives.conftest import smooth_demo
from world.wholebody.motion import MotionSource

#: The issue's bound on stepping against the rollout at the same dt [units]
#: (both use the same exact discretisation: ~1e-13 is measured).
STEP_TOL = 1e-6
#: Velocity jump allowed when the goal moves mid-motion [units/s]: position and
#: velocity are states of the spring, so only the acceleration may jump.
CONTINUITY_TOL = 1e-9
#: How close the plan must come to a moved goal after four durations [units].
GOAL_TOL = 1e-6


@pytest.fixture(scope="module")
def dmp() -> DMP:
    demo = smooth_demo(n=400)
    return DMP.learn(demo.t, demo.y, dims=("x", "y", "z", "roll", "pitch", "yaw"))


@pytest.fixture(scope="module")
def position(dmp: DMP) -> DMP:
    return dmp.subset(("x", "y", "z"))


def _run(stepper: DMPStepper, dt: float, n: int) -> np.ndarray:
    return np.array([stepper.step(dt)[0] for _ in range(n)])


def test_is_a_motion_source(position: DMP) -> None:
    stepper = DMPStepper(position)
    assert isinstance(stepper, MotionSource)
    assert stepper.n_dims == 3
    assert stepper.phase == 1.0 and not stepper.finished


@settings(max_examples=20, deadline=None)
@given(
    dt=st.sampled_from([0.004, 0.01, 0.02, 0.05]),
    shift=st.lists(st.floats(-0.2, 0.2), min_size=3, max_size=3),
    duration=st.floats(1.0, 6.0),
)
def test_stepping_agrees_with_rollout(
    position: DMP, dt: float, shift: list[float], duration: float
) -> None:
    goal = position.goal + np.array(shift)
    rollout = position.rollout(position.start, goal, duration=duration, dt=dt)
    stepper = DMPStepper(position)
    stepper.begin(position.start, goal, duration)
    planned = [stepper.step(dt) for _ in range(rollout.n_steps - 1)]
    y = np.array([p[0] for p in planned])
    yd = np.array([p[1] for p in planned])
    assert np.max(np.abs(y - rollout.y[1:])) < STEP_TOL
    assert np.max(np.abs(yd - rollout.yd[1:])) < STEP_TOL
    # The rollout ends at the last sample at or before the duration.
    stepper.step(dt)
    assert stepper.finished


def test_phase_decreases_monotonically_in_0_1(position: DMP) -> None:
    stepper = DMPStepper(position)
    stepper.begin(position.start, position.goal, 2.0)
    phases = [stepper.phase]
    for _ in range(600):
        stepper.step(0.01)
        phases.append(stepper.phase)
    assert np.all(np.diff(phases) < 0.0)
    assert 0.0 < phases[-1] < 1.0


def test_finished_after_the_nominal_duration(position: DMP) -> None:
    stepper = DMPStepper(position)
    stepper.begin(position.start, position.goal, 1.0)
    flags = []
    for _ in range(150):
        stepper.step(0.01)
        flags.append(stepper.finished)
    assert not any(flags[:99]) and all(flags[99:])


def test_phase_stops_while_the_robot_lags(position: DMP) -> None:
    free = DMPStepper(position)
    held = DMPStepper(position)
    for s in (free, held):
        s.begin(position.start, position.goal, position.duration_s)
    stuck = position.start.copy()  # the robot does not move at all
    for _ in range(200):
        free.step(0.01)
        held.step(0.01, executed=stuck)
    # After 2 s the free phase is at 0.16; the held one waited (0.33 measured).
    assert held.phase > 2 * free.phase
    assert not held.finished


def test_phase_runs_freely_when_the_robot_follows(position: DMP) -> None:
    stepper = DMPStepper(position)
    reference = DMPStepper(position)
    for s in (stepper, reference):
        s.begin(position.start, position.goal, position.duration_s)
    executed = position.start
    for _ in range(100):
        executed, _ = stepper.step(0.01, executed=executed)
        reference.step(0.01)
    assert stepper.phase == pytest.approx(reference.phase, abs=1e-4)


def test_goal_change_keeps_the_motion_continuous(position: DMP) -> None:
    stepper = DMPStepper(position)
    stepper.begin(position.start, position.goal, 3.0)
    _run(stepper, 0.01, 100)
    y_before, yd_before = stepper.position, stepper.velocity
    new_goal = position.goal + np.array([0.05, -0.05, 0.02])
    stepper.set_goal(new_goal)
    assert np.array_equal(stepper.position, y_before)
    assert np.max(np.abs(stepper.velocity - yd_before)) < CONTINUITY_TOL
    y, _ = stepper.step(0.01)
    # Only the acceleration jumps (by K * 0.05 m / tau^2 < 1 m/s^2): over 10 ms the
    # plan leaves its old course by less than 0.1 mm.
    assert np.max(np.abs(y - (y_before + 0.01 * yd_before))) < 1e-4
    _run(stepper, 0.01, 1100)
    assert np.max(np.abs(stepper.position - new_goal)) < GOAL_TOL
    assert np.array_equal(stepper.goal, new_goal)


def test_coupling_term_pushes_the_plan(position: DMP) -> None:
    calls: list[float] = []

    def push_up(y: np.ndarray, yd: np.ndarray, phase: float) -> np.ndarray:
        calls.append(phase)
        return np.array([0.0, 0.0, 0.5])

    free = position.rollout(dt=0.01)
    pushed = coupled_rollout(position, push_up, dt=0.01)
    assert len(calls) > 0
    # Pushed up all the way, and still brought onto the goal at the end.
    assert np.all(pushed.y[1:-1, 2] > free.y[1:-1, 2])
    np.testing.assert_allclose(pushed.y[-1], position.goal, atol=1e-12)
    assert np.allclose(pushed.y[:, :2], free.y[:, :2], atol=1e-12)

    def zero(y: np.ndarray, yd: np.ndarray, phase: float) -> np.ndarray:
        return np.zeros(3)

    assert (
        np.max(np.abs(coupled_rollout(position, zero, dt=0.01).y - free.y)) < STEP_TOL
    )


def test_restart_with_begin(position: DMP) -> None:
    stepper = DMPStepper(position)
    stepper.begin(position.start, position.goal, 2.0)
    first = _run(stepper, 0.01, 50)
    stepper.begin(position.start, position.goal, 2.0)
    assert stepper.phase == 1.0
    assert np.array_equal(_run(stepper, 0.01, 50), first)


def test_misuse_raises(position: DMP) -> None:
    stepper = DMPStepper(position)
    with pytest.raises(MotionNotStartedError):
        stepper.step(0.01)
    with pytest.raises(MotionNotStartedError):
        stepper.set_goal(position.goal)
    with pytest.raises(InvalidArgumentError):
        stepper.begin(np.zeros(2), position.goal, 1.0)
    with pytest.raises(InvalidArgumentError):
        stepper.begin(position.start, position.goal, 0.0)
    stepper.begin(position.start, position.goal, 1.0)
    with pytest.raises(InvalidArgumentError):
        stepper.step(0.0)
    with pytest.raises(InvalidArgumentError):
        stepper.step(0.01, executed=np.zeros(6))
    with pytest.raises(InvalidArgumentError):
        DMPStepper(position, phase_stop_gain=-1.0)


def _numpy_step(
    stepper: DMPStepper, dt: float, executed: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The next step from the stepper's state through numpy: the step before #17.

    The formulas of ``DMPStepper.step`` as they were written in numpy (the
    compiled kernel replaced them), from a copy of the state; nothing changes.
    """
    s = stepper
    assert s._fix is not None  # the end correction is on
    lag = executed - s._out[0]
    rate = 1.0 / (1.0 + s._gain * float(lag @ lag))
    decay = -s._alpha_x * rate / s._tau
    x0 = s._x
    x1 = x0 * np.exp(decay * dt)
    rows = s._rows.copy()
    rows[3] = s._b * (decay * x0 * dt)
    offset = x1 - s._centres
    psi = np.exp(-(offset * offset) * s._widths)
    dpsi = offset * psi * (-2.0 * s._widths)
    both = np.stack([psi, dpsi]) @ s._weights_aug
    mean = both[0, :-1] / both[0, -1]
    dmean = (both[1, :-1] - mean * both[1, -1]) / both[0, -1]
    shape, dshape = x1 * mean, mean + x1 * dmean
    span = s._g - s._y0
    if s._hoffmann:
        a, b = s._k * (shape - span * x1), s._k * (dshape - span)
    else:
        a, b = shape * span, dshape * span
    rows[4], rows[5] = a, b * (decay * x1 * dt)
    state = s._matrix @ rows + s._constant
    u = -np.log(x1) / s._alpha_x
    y, yd, _ = s._fix.apply(np.asarray(u), rate / s._tau, state[0], state[1])
    return np.asarray(y), np.asarray(yd)


def test_the_compiled_step_computes_the_numpy_formulas(position: DMP) -> None:
    # Step by step against numpy from the same state, with the robot lagging by a
    # few millimetres (phase stopping) and the end correction on, up to the end
    # blend's last stretch: the same plan to rounding (sums in another order).
    rng = np.random.default_rng(7)
    stepper = DMPStepper(position)
    goal = position.goal + np.array([0.05, -0.03, 0.02])
    stepper.begin(position.start, goal, 3.0)
    stepper.step(0.01)  # predicts the end: the correction is on from here
    compared = 0
    while True:
        executed = stepper.position + rng.normal(0.0, 0.004, 3)
        if -np.log(stepper.phase) / position.alpha_x > 0.99:
            break
        want_y, want_yd = _numpy_step(stepper, 0.01, executed)
        y, yd = stepper.step(0.01, executed)
        np.testing.assert_allclose(y, want_y, rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(yd, want_yd, rtol=0.0, atol=1e-11)
        compared += 1
    assert compared > 250


def test_the_end_is_predicted_by_the_same_steps_compiled(position: DMP) -> None:
    # The prediction's full steps run in one compiled loop: the same kernel calls
    # as the stepper's own Python loop, so bit for bit the same end state.
    ends = []
    for compiled in (True, False):
        stepper = DMPStepper(position, phase_stop_gain=0.0, end_at_goal=False)
        stepper.begin(position.start, position.goal + np.array([0.02, 0.0, -0.01]), 2.5)
        for _ in range(37):
            stepper.step(0.01)
        stepper._step_to_end(0.01, 2.5 - 0.37 + 0.004, compiled=compiled)
        ends.append((stepper._rows.copy(), stepper.phase, stepper.position))
    (rows_a, x_a, y_a), (rows_b, x_b, y_b) = ends
    assert np.array_equal(rows_a, rows_b) and x_a == x_b and np.array_equal(y_a, y_b)
    assert x_a < 0.02  # it stepped to about the end (alpha_x = ln 100)


@pytest.mark.parametrize("corrected", [False, True])
@pytest.mark.parametrize("coupled", [False, True])
def test_the_packed_step_is_the_step_on_separate_arrays(
    corrected: bool, coupled: bool
) -> None:
    """``_step_kernel.step`` reads its arrays from the packed state's rows: the
    same numbers, bit for bit, as :func:`advance` on separate arrays."""
    from primitives import _step_kernel as kernel
    from primitives import _step_layout as L

    rng = np.random.default_rng(7)
    n, nb = 3, 12
    vec, basis = rng.normal(size=(L.VECTOR_ROWS, n)), rng.normal(size=(3, nb))
    basis[L.WIDTHS] = np.abs(basis[L.WIDTHS]) * 50.0
    basis[L.CENTRES] = np.sort(np.abs(basis[L.CENTRES]))
    weights = rng.normal(size=(nb, n + 1))
    sums, matrix = np.empty((2, n + 1)), rng.normal(size=(2, 6))
    scalars = (0.8, 0.01, 2.0, 4.6, 1000.0, 300.0, False, 0.0101)
    for _ in range(20):
        separate = [vec[L.EXECUTED].copy(), vec[0:6].copy(), matrix.copy()]
        extra = vec[L.EXTRA : L.EXTRA + 2] if coupled else vec[L.NO_EXTRA :][:2]
        separate += [vec[L.CONSTANT : L.CONSTANT + 2].copy(), extra.copy()]
        separate += [basis[L.CENTRES].copy(), basis[L.WIDTHS].copy(), weights.copy()]
        separate += [basis[L.EXPONENT].copy(), sums.copy()]
        starts = [vec[r].copy() for r in (L.START, L.GOAL)]
        inputs = [vec[r].copy() for r in (L.SHAPE, L.SHAPE_RATE, L.INPUT, L.INPUT_RATE)]
        fixes = [vec[r].copy() for r in (L.FIX_GOAL, L.SHORTFALL)]
        fixes += [vec[L.VELOCITY_SHORTFALL].copy()]
        outs = [vec[L.OUT_Y].copy(), vec[L.OUT_YD].copy()]
        x0, dt, tau, alpha, gain, k, hoffmann, end = scalars
        expected = kernel.advance(
            x0, dt, tau, alpha, gain, *separate, *starts, k, hoffmann, *inputs, end,
            corrected, *fixes, *outs,
        )  # fmt: skip
        got = kernel.step(
            x0, dt, tau, alpha, gain, k, hoffmann, end, corrected, coupled, vec,
            basis, weights, sums, matrix,
        )  # fmt: skip
        assert got == expected
        assert np.array_equal(vec[0:6], separate[1])
        assert np.array_equal(vec[L.OUT_Y], outs[0])
        assert np.array_equal(vec[L.OUT_YD], outs[1])
        for row, array in zip(
            (L.SHAPE, L.SHAPE_RATE, L.INPUT, L.INPUT_RATE), inputs, strict=True
        ):
            assert np.array_equal(vec[row], array)
        scalars = (got[0], *scalars[1:])
