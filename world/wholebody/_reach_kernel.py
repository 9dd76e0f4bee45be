"""The reach check's search, compiled (private to ``world.wholebody.reach``).

One call runs a whole search of :class:`world.wholebody.reach.ReachCheck`: up to
``iterations`` damped Newton steps, each the grasp point's pose and Jacobian from
its compiled chain (:mod:`world.robot.chain`), the position error and the held
orientation's error, the WDLS solve (:func:`world.wholebody._follow_kernel.wdls_solve`)
and half the correction within the joint limits. The formulas are the numpy
search's (``ReachCheck.search_reference``, what the tests compare it with); the
sums run in another order, so a search that converges ends where the numpy one
does to rounding, and one that cannot reach ends far off, not always at the
same place.

Why compiled: a planning trial runs about a hundred searches of up to 200 steps
each, and in numpy every step was a dozen small-array calls and a Pinocchio pass
(1.6 of 4.2 s of such a trial under the profiler, docs/speed.md).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from world.robot._chain_kernel import pose_and_jacobian
from world.wholebody._follow_kernel import _rotation_error, wdls_solve

__all__ = ("search",)


@njit(cache=True)
def search(  # noqa: PLR0917 - numba takes positional arguments
    values: np.ndarray,
    moved: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    goal: np.ndarray,
    orientation: np.ndarray,
    hold_orientation: bool,
    iterations: int,
    stop_m: float,
    step: float,
    placements: np.ndarray,
    axes: np.ndarray,
    revolute: np.ndarray,
    source: np.ndarray,
    ratio: np.ndarray,
    column: np.ndarray,
    frame_placement: np.ndarray,
    scale: np.ndarray,
    sx: np.ndarray,
    sq_inv: np.ndarray,
    lambda_max2: float,
    epsilon: float,
) -> float:
    """Move ``values[moved]`` towards ``goal``; returns the last position error [m].

    ``values`` (the kinematics' joint order) is updated in place; ``lower`` and
    ``upper`` bound each moved joint (infinite for the base). The search stops
    once the error is below ``stop_m``.
    """
    n = moved.shape[0]
    error = math.inf
    task = np.zeros(6)
    for _ in range(iterations):
        T, jac = pose_and_jacobian(
            values, placements, axes, revolute, source, ratio, column,
            frame_placement, n,
        )  # fmt: skip
        d0, d1, d2 = goal[0] - T[0, 3], goal[1] - T[1, 3], goal[2] - T[2, 3]
        error = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        if error < stop_m:
            break
        task[0], task[1], task[2] = d0, d1, d2
        if hold_orientation:
            rot = _rotation_error(orientation, np.ascontiguousarray(T[:3, :3]))
            task[3], task[4], task[5] = rot[0], rot[1], rot[2]
        qd = wdls_solve(jac, task, scale, sx, sq_inv, lambda_max2, epsilon)
        for c in range(n):
            k = moved[c]
            values[k] = min(upper[c], max(lower[c], values[k] + step * qd[c]))
    return error
