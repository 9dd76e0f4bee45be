"""The drivers' per-period loop over the servos, compiled (``world.robot.drivers``).

The first call in a process compiles it or loads it from numba's cache
(``cache=True``: ``__pycache__`` beside this file).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ("clamp_set_points",)


@njit(cache=True)
def clamp_set_points(
    act: np.ndarray,
    qpos: np.ndarray,
    act_at: np.ndarray,
    qpos_at: np.ndarray,
    limits: np.ndarray,
) -> None:
    """Pull set point ``act[act_at[i]]`` within ``limits[i]`` of its joint's position.

    The following-error limit of ``FollowingErrorLimit.tick``, with the same
    comparisons and sums (IEEE doubles either way, so the same bits).
    """
    for i in range(act_at.shape[0]):
        a = act_at[i]
        q = qpos[qpos_at[i]]
        limit = limits[i]
        error = act[a] - q
        if error > limit:
            act[a] = q + limit
        elif error < -limit:
            act[a] = q - limit
