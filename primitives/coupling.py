"""``CouplingTerm``: an external acceleration added to a DMP's transformation system.

A coupling term (obstacle avoidance as a repulsive potential, Park et al. 2008; a
force reaction) is called every step with the planned state and the phase, in a
rollout (:meth:`primitives.dmp.DMP.rollout`) and in online stepping
(:class:`primitives.stepper.DMPStepper`).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ("CouplingTerm",)


class CouplingTerm(Protocol):
    """An external acceleration added to the transformation system."""

    def __call__(
        self, y: NDArray[np.float64], yd: NDArray[np.float64], phase: float
    ) -> ArrayLike:
        """Return the coupling acceleration ``(n_dims,)`` in [unit/s^2].

        Args:
            y: planned position ``(n_dims,)`` at the start of the step.
            yd: planned velocity ``(n_dims,)``.
            phase: the phase in (0, 1].
        """
        ...
