"""A primitive rolled out or stepped to a new goal ends at that goal, at rest."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from primitives import DMP, DMPStepper, coupled_rollout
from primitives.end_blend import END_SHARE, EndCorrection
from tests.primitives.conftest import smooth_demo

#: How close the end must be to the goal [m]: the correction is exact up to rounding.
END_TOL = 1e-9
#: A 10 cm goal shift ends this far short without the correction [m] (the issue
#: measured 2.5 mm on the grasp primitive; the smooth demonstration's is similar).
SHORT_WITHOUT_M = 1e-3
#: Largest velocity change between two 10 ms samples of a corrected plan [m/s]:
#: position and velocity stay continuous, the correction only bends them.
VELOCITY_STEP_MPS = 0.01


@pytest.fixture(scope="module")
def position() -> DMP:
    demo = smooth_demo(n=400)
    dmp = DMP.learn(demo.t, demo.y, dims=("x", "y", "z", "roll", "pitch", "yaw"))
    return dmp.subset(("x", "y", "z"))


@pytest.mark.parametrize(
    ("formulation", "alpha_x", "short"),
    # Eq. 6 scales the learned shape, its own arrival included, with g - y0, so
    # it arrives; the Hoffmann form keeps the demonstrated shape and falls short.
    [("hoffmann", math.log(100.0), True), ("ijspeert", 1.0, False)],
    ids=["hoffmann", "paper"],
)
def test_a_shifted_goal_is_reached_at_rest_at_the_nominal_end(
    formulation: str, alpha_x: float, short: bool
) -> None:
    demo = smooth_demo(n=400)
    dims = ("x", "y", "z", "roll", "pitch", "yaw")
    learned = DMP.learn(
        demo.t, demo.y, formulation=formulation, alpha_x=alpha_x, dims=dims
    )
    dmp = learned.subset(("x", "y", "z"))
    goal = dmp.goal + np.array([0.10, 0.0, 0.0])
    raw = dmp.rollout(goal=goal, dt=0.01, end_at_goal=False)
    fixed = dmp.rollout(goal=goal, dt=0.01)
    assert bool(np.linalg.norm(raw.y[-1] - goal) > SHORT_WITHOUT_M) is short
    np.testing.assert_allclose(fixed.y[-1], goal, atol=END_TOL)
    np.testing.assert_allclose(fixed.yd[-1], 0.0, atol=END_TOL)
    # Before the last share the plan is the DMP's own.
    before = fixed.t < (1.0 - END_SHARE) * dmp.duration_s - 1e-9
    np.testing.assert_array_equal(fixed.y[before], raw.y[before])
    assert np.max(np.abs(np.diff(fixed.yd, axis=0))) < VELOCITY_STEP_MPS


def test_past_the_end_the_plan_stays_at_the_goal(position: DMP) -> None:
    goal = position.goal + np.array([0.0, -0.05, 0.03])
    longer = position.rollout(goal=goal, dt=0.01, horizon_s=2.0 * position.duration_s)
    after = longer.t >= position.duration_s
    np.testing.assert_allclose(longer.y[after], np.broadcast_to(goal, (after.sum(), 3)))
    np.testing.assert_allclose(longer.yd[after], 0.0)


@settings(max_examples=15, deadline=None)
@given(
    dt=st.sampled_from([0.004, 0.01, 0.03]),
    shift=st.lists(st.floats(-0.2, 0.2), min_size=3, max_size=3),
    duration=st.floats(1.0, 6.0),
)
def test_the_stepper_ends_at_the_goal_like_the_rollout(
    position: DMP, dt: float, shift: list[float], duration: float
) -> None:
    goal = position.goal + np.array(shift)
    stepper = DMPStepper(position)
    stepper.begin(position.start, goal, duration)
    while not stepper.finished:
        y, yd = stepper.step(dt)
    np.testing.assert_allclose(y, goal, atol=END_TOL)
    np.testing.assert_allclose(yd, 0.0, atol=END_TOL)
    rollout = position.rollout(position.start, goal, duration=duration, dt=dt)
    stepper.begin(position.start, goal, duration)
    stepped = np.array([stepper.step(dt)[0] for _ in range(rollout.n_steps - 1)])
    assert np.max(np.abs(stepped - rollout.y[1:])) < 1e-6


def test_a_lagging_robot_still_ends_on_the_goal(position: DMP) -> None:
    # Phase stopping stretches the motion; the plan still arrives on the goal.
    goal = position.goal + np.array([0.1, 0.0, 0.0])
    stepper = DMPStepper(position)
    stepper.begin(position.start, goal, 2.0)
    executed = position.start.copy()
    steps = 0
    while not stepper.finished:
        planned, _ = stepper.step(0.01, executed)
        executed = executed + 0.5 * (planned - executed)  # half way each step
        steps += 1
    assert steps > 200  # slower than the nominal 2 s
    np.testing.assert_allclose(stepper.position, goal, atol=END_TOL)


def test_a_goal_moved_late_is_still_the_end(position: DMP) -> None:
    goal = position.goal + np.array([0.05, 0.0, 0.0])
    stepper = DMPStepper(position)
    stepper.begin(position.start, position.goal, 2.0)
    for _ in range(190):  # inside the last share
        stepper.step(0.01)
    stepper.set_goal(goal)
    while not stepper.finished:
        stepper.step(0.01)
    np.testing.assert_allclose(stepper.position, goal, atol=END_TOL)


def test_off_gives_the_transformation_system(position: DMP) -> None:
    goal = position.goal + np.array([0.1, 0.0, 0.0])
    raw = position.rollout(goal=goal, dt=0.01, end_at_goal=False)
    stepper = DMPStepper(position, end_at_goal=False)
    stepper.begin(position.start, goal, position.duration_s)
    stepped = np.array([stepper.step(0.01)[0] for _ in range(raw.n_steps - 1)])
    assert np.max(np.abs(stepped - raw.y[1:])) < 1e-9
    coupled = coupled_rollout(
        position, lambda y, yd, x: np.zeros(3), goal=goal, dt=0.01, end_at_goal=False
    )
    assert np.max(np.abs(coupled.y - raw.y)) < 1e-9


def test_one_time_is_corrected_bitwise_as_the_array_path() -> None:
    # A stepped motion corrects one u per period through plain floats; it must
    # give exactly what the array path gives (the same trial, the same record).
    rng = np.random.default_rng(5)
    for _ in range(2000):
        n = 3
        fix = EndCorrection(
            rng.normal(size=n), rng.normal(size=n), rng.normal(size=n), 4.0
        )
        u = float(rng.choice([rng.uniform(0.0, 1.3), 0.8, 1.0, 0.0]))
        rate = float(rng.uniform(0.0, 0.5))
        y, yd, ydd = rng.normal(size=(3, n))
        one = fix.apply(np.asarray(u), rate, y, yd, ydd)
        many = fix.apply(np.array([u]), np.asarray(rate), y[None], yd[None], ydd[None])
        for a, b in zip(one, many, strict=True):
            assert a is not None and b is not None
            assert np.array_equal(a, b[0]), (u, a, b)
