"""Shared demonstrations for the primitives tests."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
from numpy.typing import NDArray

from primitives import PAPER_DIMS

#: Duration and sample count of the smooth reference demonstration.
SMOOTH_DURATION_S = 5.0
SMOOTH_SAMPLES = 1000


@dataclass(frozen=True)
class Demo:
    t: NDArray[np.float64]
    y: NDArray[np.float64]


def smooth_demo(n: int = SMOOTH_SAMPLES, duration_s: float = SMOOTH_DURATION_S) -> Demo:
    """A rest-to-rest 6-D motion: minimum-jerk transitions plus bumps."""
    t = np.linspace(0.0, duration_s, n)
    s = t / duration_s
    progress = 10 * s**3 - 15 * s**4 + 6 * s**5
    bump = 16 * s**2 * (1 - s) ** 2
    start = np.array([0.30, 0.00, 0.80, 1.50, 0.10, -0.20])
    goal = np.array([0.60, 0.05, 0.75, 1.60, 0.00, 0.10])
    height = np.array([0.00, 0.03, 0.04, 0.10, 0.05, 0.02])
    y = start + (goal - start) * progress[:, None] + height * bump[:, None]
    return Demo(t=t, y=y)


@pytest.fixture(scope="session")
def demo() -> Demo:
    return smooth_demo()


@pytest.fixture(scope="session")
def dims() -> tuple[str, ...]:
    return PAPER_DIMS
