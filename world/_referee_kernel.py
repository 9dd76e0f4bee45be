"""The referee's per-period contact arithmetic, compiled (``world.referee``).

The same products, sums and comparisons in the same order as the plain Python it
replaced (IEEE doubles and the C library's ``sqrt`` either way, so the same bits:
``tests/world/test_referee.py`` compares them).

The first call in a process compiles it or loads it from numba's cache
(``cache=True``: ``__pycache__`` beside this file).
"""

# The maxima are raised with explicit comparisons, not max(): the same choice as
# Python's max(kept, new) makes, written out for the compiled code.
# ruff: noqa: PLR1730

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ("contact_forces", "observe")


@njit(cache=True)
def _norm3(s: np.ndarray, i: int) -> float:
    return math.sqrt(s[i] * s[i] + s[i + 1] * s[i + 1] + s[i + 2] * s[i + 2])


@njit(cache=True)
def contact_forces(
    sensordata: np.ndarray, table_at: int, env_at: np.ndarray
) -> tuple[float, float]:
    """The robot-table force and the largest robot-environment force now [N].

    Args:
        sensordata: MuJoCo's sensor readings.
        table_at: the first force component of the robot-table net-force sensor.
        env_at: the first force components of the robot's other net-force
            sensors (floor, obstacles, furniture).
    """
    table = _norm3(sensordata, table_at)
    env = table
    for k in range(env_at.shape[0]):
        force = _norm3(sensordata, env_at[k])
        if force > env:
            env = force
    return table, env


@njit(cache=True)
def observe(
    sensordata: np.ndarray,
    table_at: int,
    env_at: np.ndarray,
    base_at: int,
    maxima: np.ndarray,
) -> bool:
    """Raise the force maxima to this period's forces; whether the base touches.

    Args:
        sensordata: MuJoCo's sensor readings.
        table_at: as :func:`contact_forces`.
        env_at: as :func:`contact_forces`.
        base_at: the first force component of the base's net-force sensor (its
            contact count just before).
        maxima: the robot-table, robot-environment and base maxima [N], raised
            in place.
    """
    table, env = contact_forces(sensordata, table_at, env_at)
    base = _norm3(sensordata, base_at)
    if table > maxima[0]:
        maxima[0] = table
    if env > maxima[1]:
        maxima[1] = env
    if base > maxima[2]:
        maxima[2] = base
    return bool(sensordata[base_at - 1] > 0)
