"""Whole physics steps: is a duration a whole number of simulation timesteps?

The simulation checks every controller period and every ``advance`` against its
timestep, the runner checks the tick period before the first tick: one rule,
written here (like dm_control's ``_check_timesteps_divisible``).
"""

from __future__ import annotations

import math

__all__ = ("whole_steps",)

#: Relative slack: ``1 / rate`` in floating point is off by ~1e-16 relative; a
#: wrong rate by >= 1e-3.
_RTOL = 1e-9


def whole_steps(duration_s: float, timestep_s: float) -> int | None:
    """The number of timesteps in ``duration_s``, or ``None`` if not whole.

    Args:
        duration_s: a period or duration [s].
        timestep_s: the physics timestep [s], > 0.

    Returns:
        The step count (at least 1), or ``None`` when the duration is not a
        positive whole number of steps (or not finite).
    """
    if not (math.isfinite(duration_s) and math.isfinite(timestep_s)):
        return None
    steps = round(duration_s / timestep_s)
    if steps < 1:
        return None
    if abs(steps * timestep_s - duration_s) > _RTOL * max(1.0, abs(duration_s)):
        return None
    return steps
