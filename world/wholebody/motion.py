"""The stepping protocol of motions that the whole-body server follows.

``world`` never imports ``primitives``: the server accepts any object with this
shape. A DMP from ``primitives`` satisfies it structurally, and so can a straight
line, a spline or a test double.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

__all__ = ("MotionSource",)


@runtime_checkable
class MotionSource(Protocol):
    """A Cartesian motion produced one control step at a time, in sim time.

    Contract:
        * :meth:`begin` (re)starts the motion from ``start`` towards ``goal`` over a
          nominal ``duration_s``; it may be called again to restart.
        * :meth:`step` advances by ``dt_s`` seconds and returns the planned position
          and velocity, both of shape ``(n_dims,)``. ``executed`` is the position the
          robot actually reached; a motion may slow its phase while the executed
          position lags the plan (phase stopping). It must not raise for a lag.
        * :meth:`set_goal` moves the goal mid-motion; the motion stays continuous.
        * :attr:`phase` decreases monotonically from 1 at :meth:`begin` towards 0.
        * :attr:`finished` is true once the nominal duration has elapsed (in phase
          time); the caller decides convergence from the executed state.
    """

    @property
    def n_dims(self) -> int:
        """Number of Cartesian dimensions stepped (3 for a position)."""
        ...

    @property
    def phase(self) -> float:
        """The phase in (0, 1]: 1 at the start, decaying towards 0."""
        ...

    @property
    def finished(self) -> bool:
        """Whether the nominal duration has elapsed."""
        ...

    def begin(
        self, start: NDArray[np.float64], goal: NDArray[np.float64], duration_s: float
    ) -> None:
        """Start the motion from ``start`` to ``goal`` (each ``(n_dims,)``) in [s]."""
        ...

    def set_goal(self, goal: NDArray[np.float64]) -> None:
        """Change the goal ``(n_dims,)`` mid-motion."""
        ...

    def step(
        self, dt_s: float, executed: NDArray[np.float64] | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Advance by ``dt_s`` [s]; return planned position, velocity ``(n_dims,)``."""
        ...
