r"""The two forcing-term formulations: how the learned shape enters the motion.

Both share the transformation system (the paper's eq. 1, in Ijspeert et al. 2013's
second-order form, with :math:`K = \alpha_y \beta_y` and :math:`D = \alpha_y`):

.. math::

    \tau^2 \ddot y = K (g - y) - D \tau \dot y + u(x) + \tau^2 c

and differ in the input :math:`u` built from the shape :math:`s(x)`
(:mod:`primitives.basis`):

``"ijspeert"`` (the paper's eq. 6; Ijspeert et al. 2013, eq. 2.3)
    :math:`u = (g - y_0) \, s(x)`. The shape is scaled by the start-goal distance:
    a dimension with :math:`g = y_0` loses its shape, one where :math:`g - y_0`
    changes sign is mirrored, and learning from a demonstration whose start and
    goal (nearly) coincide divides by (nearly) zero.

``"hoffmann"`` (Hoffmann et al. 2009, eq. 6; Pastor et al. 2009, eq. 2)
    :math:`u = K \, (s(x) - (g - y_0) \, x)`. The shape is learned in the units of
    the dimension and added as it was demonstrated; the term :math:`-K (g - y_0) x`
    cancels the jump of the spring to a far goal at the start. The demonstrated
    shape is kept for any start and goal, including :math:`g = y_0` and a reversed
    :math:`g - y_0`.

:math:`c` is an external coupling acceleration (e.g. obstacle repulsion), zero
unless a coupling term is given to the stepper.
"""

from __future__ import annotations

from typing import Literal, get_args

import numpy as np
from numpy.typing import NDArray

__all__ = ("FORMULATIONS", "Formulation", "forcing_input", "shape_target")

#: The formulation names (see the module docstring).
Formulation = Literal["ijspeert", "hoffmann"]

#: All formulation names, for messages and command-line choices.
FORMULATIONS: tuple[str, ...] = get_args(Formulation)

# |g - y0| below this fraction of a dimension's extent is rounding, i.e. zero.
_ZERO_SPAN = 1e-12


def forcing_input(
    formulation: Formulation,
    *,
    s: NDArray[np.float64],
    ds_dx: NDArray[np.float64],
    x: NDArray[np.float64],
    start: NDArray[np.float64],
    goal: NDArray[np.float64],
    stiffness: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    r"""Return the input :math:`u` and its phase derivative :math:`du/dx`.

    Args:
        formulation: "ijspeert" or "hoffmann".
        s: the shape :math:`s(x)`, shape ``(n, n_dims)``.
        ds_dx: :math:`ds/dx`, shape ``(n, n_dims)``.
        x: the phases, shape ``(n,)``.
        start: :math:`y_0`, shape ``(n_dims,)``.
        goal: :math:`g`, shape ``(n_dims,)``.
        stiffness: :math:`K = \alpha_y \beta_y`.

    Returns:
        ``(u, du_dx)``, each of shape ``(n, n_dims)``.
    """
    span = goal - start
    if formulation == "ijspeert":
        return s * span, ds_dx * span
    return stiffness * (s - span * x[:, None]), stiffness * (ds_dx - span)


def shape_target(
    formulation: Formulation,
    *,
    force: NDArray[np.float64],
    x: NDArray[np.float64],
    start: NDArray[np.float64],
    goal: NDArray[np.float64],
    stiffness: float,
) -> NDArray[np.float64]:
    r"""Invert :func:`forcing_input`: the shape that produces a demonstrated input.

    Args:
        formulation: "ijspeert" or "hoffmann".
        force: :math:`u = \tau^2 \ddot y + D \tau \dot y - K (g - y)` along a
            demonstration, shape ``(n, n_dims)``.
        x: the phases, shape ``(n,)``.
        start: :math:`y_0` of the demonstration, shape ``(n_dims,)``.
        goal: :math:`g` of the demonstration, shape ``(n_dims,)``.
        stiffness: :math:`K`.

    Returns:
        The target :math:`s(x)`, shape ``(n, n_dims)``. For "ijspeert", dimensions
        with :math:`g = y_0` (to rounding) get a zero target: eq. 6 cannot carry a
        shape there. A small but real span is divided by, as the paper did.
    """
    span = goal - start
    if formulation == "ijspeert":
        # A span at rounding level of the motion's range is a zero span.
        extent = np.ptp(force, axis=0) / stiffness + np.abs(span)
        zero = np.abs(span) <= _ZERO_SPAN * extent
        safe = np.where(zero, 1.0, span)
        return np.where(zero, 0.0, force / safe)
    return force / stiffness + span * x[:, None]
