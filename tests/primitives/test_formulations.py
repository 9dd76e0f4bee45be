"""The paper's limit of eq. 6 (ijspeert) and its fix (hoffmann).

The dining-table demonstration bends above the straight start-goal line in the
x-z plane (concave: high over the table edge, then down and level). Executed from
a pregrasp below the grasp point, as the low pregrasp at the coffee table can be,
g - y0 changes sign in z: eq. 6 mirrors the bend below the line, towards the table
top; the hoffmann formulation keeps it above.
"""

from __future__ import annotations

import numpy as np
import pytest

from common.paths import configs_dir
from primitives import DMP, load_demonstration

DINING_DEMO = configs_dir() / "demos" / "synthetic" / "grasp_dining.csv"
#: A coffee-table execution: start 0.30 m behind and 0.04 m below the goal.
COFFEE_START = np.array([0.28, 0.03, 0.43])
COFFEE_GOAL = np.array([0.58, 0.05, 0.47])
#: Share of the demonstrated bend a formulation must keep (or mirror) to count:
#: hoffmann keeps it exactly when x has the same travel, and x moves 0.30 m in both.
BEND_SHARE = 0.5
#: Largest excursion from the straight line, relative to the demonstrated one,
#: that counts as "bounded" when the demonstration has g = y0 in a dimension.
BOUNDED_FACTOR = 2.0


def _bend(y: np.ndarray) -> float:
    """Signed area between an x-z path and its start-goal chord [m^2] (> 0: above)."""
    x, z = y[:, 0], y[:, 2]
    chord = z[0] + (z[-1] - z[0]) * (x - x[0]) / (x[-1] - x[0])
    return float(np.trapezoid(z - chord, x))


@pytest.fixture(scope="module")
def dining() -> dict[str, DMP]:
    demo = load_demonstration(DINING_DEMO, dims=("x", "y", "z"))
    return {
        f: DMP.learn(demo.t, demo.y, formulation=f, dims=demo.dims)
        for f in ("ijspeert", "hoffmann")
    }


def test_dining_demonstration_is_concave(dining: dict[str, DMP]) -> None:
    for dmp in dining.values():
        assert _bend(dmp.rollout().y) > 0.0


def test_eq6_mirrors_the_bend_when_g_minus_y0_changes_sign(
    dining: dict[str, DMP],
) -> None:
    demonstrated = _bend(dining["hoffmann"].rollout().y)
    mirrored = _bend(dining["ijspeert"].rollout(COFFEE_START, COFFEE_GOAL).y)
    kept = _bend(dining["hoffmann"].rollout(COFFEE_START, COFFEE_GOAL).y)
    assert mirrored < -BEND_SHARE * demonstrated  # convex: towards the table
    assert kept > BEND_SHARE * demonstrated  # concave, as demonstrated


def test_eq6_loses_the_shape_when_g_equals_y0(dining: dict[str, DMP]) -> None:
    level_start = np.array([0.28, 0.03, 0.47])  # as high as the goal
    flat = dining["ijspeert"].rollout(level_start, COFFEE_GOAL).y[:, 2]
    kept = dining["hoffmann"].rollout(level_start, COFFEE_GOAL).y[:, 2]
    assert np.ptp(flat) < 1e-12
    assert np.ptp(kept) > 0.01


def _detour_demo(end_offset: float) -> tuple[np.ndarray, np.ndarray]:
    """x moves 0.3 m; z rises 0.05 m and comes back to within ``end_offset``."""
    t = np.linspace(0.0, 4.0, 400)
    s = t / 4.0
    progress = 10 * s**3 - 15 * s**4 + 6 * s**5
    y = np.column_stack(
        [0.3 * progress, 0.05 * 16 * s**2 * (1 - s) ** 2 + end_offset * progress]
    )
    return t, y


@pytest.mark.parametrize("end_offset", [0.0, 1e-4])
def test_hoffmann_stays_bounded_when_the_demonstration_has_g_equal_y0(
    end_offset: float,
) -> None:
    t, y = _detour_demo(end_offset)
    hoffmann = DMP.learn(t, y, formulation="hoffmann", dims=("x", "z"))
    ijspeert = DMP.learn(t, y, formulation="ijspeert", dims=("x", "z"))
    goal = hoffmann.goal + np.array([0.0, 0.02])  # the object is 2 cm higher
    kept = hoffmann.rollout(goal=goal).y[:, 1]
    scaled = ijspeert.rollout(goal=goal).y[:, 1]
    # The detour stays the demonstrated 5 cm on top of the 2 cm climb.
    assert np.max(np.abs(kept)) < BOUNDED_FACTOR * (0.05 + 0.02)
    assert np.max(kept) > 0.04
    # Eq. 6 divides the demonstrated detour by the (near) zero span: the shape is
    # either gone (an exactly zero span) or scaled up hundreds of times.
    lost = np.max(scaled) <= 0.02 + 1e-9
    exploded = np.max(np.abs(scaled)) > 100 * (0.05 + 0.02)
    assert lost or exploded
