r"""The canonical (phase) system and the Gaussian basis functions of the forcing term.

Canonical system (Ijspeert et al. 2013, eq. 2.2), with :math:`\tau` the duration:

.. math::

    \tau \dot x = -\alpha_x x, \qquad x(0) = 1, \qquad x(t) = e^{-\alpha_x t / \tau}

Basis functions (the paper's eq. 7, written with :math:`h_i = 1 / (2 \sigma_i^2)`):

.. math::

    \psi_i(x) = \exp(-h_i (x - c_i)^2)

and the phase-gated shape the forcing term is built from, for weights
:math:`w_{d,i}` of dimension :math:`d`:

.. math::

    s_d(x) = x \, \frac{\sum_i \psi_i(x) w_{d,i}}{\sum_i \psi_i(x)}
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from primitives.errors import InvalidArgumentError

__all__ = (
    "DEFAULT_ALPHA_X",
    "DEFAULT_OVERLAP",
    "PAPER_ALPHA_X",
    "BasisFunctions",
    "WidthRule",
    "phase",
)

#: Phase decay rate: the phase is 0.01 at the nominal end, so the forcing term has
#: faded there. The authors' code used 1.0, which leaves the phase at 0.37 and the
#: forcing term still pushing when the motion should be over.
DEFAULT_ALPHA_X: float = math.log(100.0)

#: The authors' phase decay rate (METHOD.md section 4), for reproducing the paper.
PAPER_ALPHA_X: float = 1.0

#: Value of a basis function at its neighbours' centres for the "overlap" rule.
DEFAULT_OVERLAP: float = 0.5

#: How the widths are chosen: "overlap" gives every basis function the value
#: ``overlap`` at its neighbours' centres; "paper" is the authors'
#: ``h_i = N**1.5 / (c_i * alpha_x)`` (tuned for alpha_x = 1; with a phase that
#: decays to 0.01 its last functions overlap so much that the end of a motion is
#: reproduced 100 times worse).
WidthRule = Literal["overlap", "paper"]

# Below this sum of Gaussians they are rescaled before being normalised.
_UNDERFLOW = 1e-200


def phase(
    t: ArrayLike, duration_s: float, alpha_x: float = DEFAULT_ALPHA_X
) -> NDArray[np.float64]:
    r"""Evaluate the phase :math:`x(t) = e^{-\alpha_x t / \tau}`.

    Args:
        t: times since the start in [s], any shape.
        duration_s: the time constant :math:`\tau` (the nominal duration) in [s].
        alpha_x: decay rate [1].

    Returns:
        The phase, same shape as ``t``, 1 at ``t = 0``.
    """
    return np.exp(-alpha_x * np.asarray(t, dtype=np.float64) / duration_s)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class BasisFunctions:
    r"""Gaussian basis functions in the phase (the paper's eq. 7).

    Attributes:
        centres: :math:`c_i`, shape ``(n_basis,)``, in (0, 1].
        widths: :math:`h_i = 1 / (2 \sigma_i^2)`, shape ``(n_basis,)``, > 0.

    Raises:
        InvalidArgumentError: shapes differ, fewer than two functions, or a value
            out of range.
    """

    centres: NDArray[np.float64]
    widths: NDArray[np.float64]

    def __post_init__(self) -> None:
        centres = np.array(self.centres, dtype=np.float64)
        widths = np.array(self.widths, dtype=np.float64)
        if centres.ndim != 1 or centres.shape != widths.shape or centres.size < 2:
            raise InvalidArgumentError(
                "basis centres and widths must be two 1-D arrays of the same length "
                f">= 2, got shapes {centres.shape} and {widths.shape}"
            )
        if not (np.all(np.isfinite(centres)) and np.all(np.isfinite(widths))):
            raise InvalidArgumentError("basis centres and widths must be finite")
        if np.any(widths <= 0.0) or np.any(centres <= 0.0) or np.any(centres > 1.0):
            raise InvalidArgumentError(
                "basis widths must be > 0 and centres in (0, 1] (they are phases)"
            )
        centres.setflags(write=False)
        widths.setflags(write=False)
        object.__setattr__(self, "centres", centres)
        object.__setattr__(self, "widths", widths)

    @classmethod
    def make(
        cls,
        n_basis: int,
        alpha_x: float = DEFAULT_ALPHA_X,
        rule: WidthRule = "overlap",
        overlap: float = DEFAULT_OVERLAP,
    ) -> BasisFunctions:
        r"""Place ``n_basis`` functions evenly in time over the nominal duration.

        Centres are :math:`c_i = e^{-\alpha_x t_i}` for :math:`t_i` evenly spaced in
        [0, 1] (the authors' placement). Widths follow ``rule``.

        Args:
            n_basis: number of functions, >= 2.
            alpha_x: the phase decay rate the centres are placed for.
            rule: "overlap" or "paper" (see :data:`WidthRule`).
            overlap: for "overlap", the value at a neighbour's centre, in (0, 1).

        Returns:
            The basis.

        Raises:
            InvalidArgumentError: ``n_basis < 2``, ``alpha_x <= 0`` or ``overlap``
                outside (0, 1).
        """
        if n_basis < 2:
            raise InvalidArgumentError(f"n_basis must be >= 2, got {n_basis}")
        if not alpha_x > 0.0:
            raise InvalidArgumentError(f"alpha_x must be > 0, got {alpha_x}")
        centres = np.exp(-alpha_x * np.linspace(0.0, 1.0, n_basis))
        if rule == "paper":
            widths = n_basis**1.5 / (centres * alpha_x)
        elif rule == "overlap":
            if not 0.0 < overlap < 1.0:
                raise InvalidArgumentError(f"overlap must be in (0, 1), got {overlap}")
            gaps = np.abs(np.diff(centres))
            gaps = np.append(gaps, gaps[-1])
            widths = math.log(1.0 / overlap) / gaps**2
        else:
            raise InvalidArgumentError(
                f"unknown width rule {rule!r}; valid choices: overlap, paper"
            )
        return cls(centres=centres, widths=widths)

    @property
    def n_basis(self) -> int:
        """Number of basis functions."""
        return int(self.centres.shape[0])

    def activations(self, x: ArrayLike) -> NDArray[np.float64]:
        r"""Evaluate the basis, each row scaled so that its largest entry is 1.

        The common scale cancels in every normalised quantity and keeps phases far
        from all centres (long after the nominal end) from underflowing to 0/0.

        Args:
            x: phases, shape ``(n,)``.

        Returns:
            :math:`\psi_i(x) / \max_j \psi_j(x)`, shape ``(n, n_basis)``.
        """
        x = np.asarray(x, dtype=np.float64).reshape(-1)
        exponent = -self.widths * (x[:, None] - self.centres) ** 2
        psi: NDArray[np.float64] = np.exp(
            exponent - exponent.max(axis=1, keepdims=True)
        )
        return psi

    def design(self, x: ArrayLike) -> NDArray[np.float64]:
        r"""Regression features :math:`x \psi_i(x) / \sum_j \psi_j(x)`.

        Args:
            x: phases, shape ``(n,)``.

        Returns:
            Shape ``(n, n_basis)``: ``design(x) @ w`` is :math:`s(x)`.
        """
        x = np.asarray(x, dtype=np.float64).reshape(-1)
        psi = self.activations(x)
        features: NDArray[np.float64] = (
            x[:, None] * psi / psi.sum(axis=1, keepdims=True)
        )
        return features

    def shape(
        self, x: ArrayLike, weights: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Evaluate :math:`s(x)` and its derivative :math:`ds/dx` for every dimension.

        Args:
            x: phases, shape ``(n,)``.
            weights: shape ``(n_dims, n_basis)``.

        Returns:
            ``(s, ds_dx)``, each of shape ``(n, n_dims)``.
        """
        x = np.asarray(x, dtype=np.float64).reshape(-1)
        offset = x[:, None] - self.centres
        exponent = -self.widths * offset**2
        psi = np.exp(exponent)
        total = psi.sum(axis=1, keepdims=True)
        if not np.all(total > _UNDERFLOW):
            # Phases far past the last centre: rescale each row by its largest
            # Gaussian, which cancels in every normalised quantity below.
            psi = np.exp(exponent - exponent.max(axis=1, keepdims=True))
            total = psi.sum(axis=1, keepdims=True)
        dpsi = -2.0 * self.widths * offset * psi
        dtotal = dpsi.sum(axis=1, keepdims=True)
        weighted = psi @ weights.T
        dweighted = dpsi @ weights.T
        mean = weighted / total
        dmean = (dweighted - mean * dtotal) / total
        return x[:, None] * mean, mean + x[:, None] * dmean
