r"""One iteration of the reach search's arithmetic, compiled with numba (private).

:class:`world.wholebody.reach.ReachCheck` iterates a damped Newton step on the
robot's kinematic model: the orientation error :math:`\log(R_d R^T)^\vee`, the
WDLS solve on the 6-D task (:meth:`world.wholebody.ik.WDLSSolver.solve`), half the
step, the joint limits. Pinocchio's pose and Jacobian stay outside (they are one
call). Why compiled: ``plan_grasp`` runs thousands of these iterations per plan
(a planning trial's reach searches took 1.34 s of its 3.06 s under the profiler,
docs/speed.md), each a dozen small-array numpy calls whose overhead is larger
than their arithmetic. The numbers agree with the numpy reference
(:meth:`ReachCheck.search_reference`) to rounding, not bitwise (LAPACK's SVD
through numba, products summed in another order); tests/world/test_reach.py
compares them.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from world.wholebody._follow_kernel import _rotation_error

__all__ = ("reach_step",)


@njit(cache=True)
def reach_step(  # noqa: PLR0917 - numba takes positional arguments
    values: np.ndarray,
    at: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    rotation: np.ndarray,
    jac: np.ndarray,
    delta: np.ndarray,
    orientation: np.ndarray,
    use_orientation: bool,
    scale: np.ndarray,
    sx: np.ndarray,
    sq_inv: np.ndarray,
    lambda_max2: float,
    epsilon: float,
    step: float,
) -> None:
    """Move ``values[at]`` one damped WDLS step towards the goal, in place.

    Args:
        values: the search state in the kinematics' joint order (n_q,).
        at: the indices of the moved joints in ``values`` (n,), in ``jac``'s
            column order.
        lower: their lower limits (n,), -inf for an unlimited joint.
        upper: their upper limits (n,), +inf for an unlimited joint.
        rotation: the grasp frame's rotation now (3, 3).
        jac: the task Jacobian (6, n).
        delta: the position error, goal minus now (3,).
        orientation: the orientation to hold (3, 3).
        use_orientation: hold ``orientation`` (else the rotation rows get 0).
        scale: the WDLS solver's row-and-column weighting (6, n).
        sx: the square roots of its task weights (6,).
        sq_inv: one over the square roots of its joint weights (n,).
        lambda_max2: its largest damping, squared.
        epsilon: the smallest singular value below which it damps.
        step: the fraction of the full correction taken.
    """
    task = np.zeros(6)
    task[:3] = delta
    if use_orientation:
        task[3:] = _rotation_error(orientation, rotation)
    u, s, vt = np.linalg.svd(jac * scale, full_matrices=False)
    smallest = s[-1]
    lam2 = 0.0
    if smallest < epsilon:
        lam2 = lambda_max2 * (1.0 - (smallest / epsilon) ** 2)
    gains = np.zeros(s.shape[0])
    for i in range(s.shape[0]):
        if lam2 > 0.0:
            gains[i] = s[i] / (s[i] * s[i] + lam2)
        elif s[i] > 1e-12:
            gains[i] = 1.0 / s[i]
    qd = sq_inv * (vt.T @ (gains * (u.T @ (sx * task))))
    for i in range(at.shape[0]):
        k = at[i]
        value = values[k] + step * qd[i]
        values[k] = min(upper[i], max(lower[i], value))
