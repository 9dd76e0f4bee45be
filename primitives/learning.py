r"""Learning the forcing-term weights from demonstrations (imitation).

Along a demonstration :math:`y(t)` of duration :math:`\tau`, the input that makes the
transformation system reproduce it is

.. math::

    u(t) = \tau^2 \ddot y + D \tau \dot y - K (g - y),

which :func:`primitives.formulation.shape_target` turns into a target for the
shape :math:`s(x) = x \sum_i \psi_i w_i / \sum_i \psi_i`. The weights are fitted per
dimension by one of:

``"ridge"``
    least squares over all basis functions at once, with a Tikhonov term
    :math:`\lambda \bar a \lVert w \rVert^2` (:math:`\bar a` the mean diagonal of
    :math:`A^T A`, so :math:`\lambda` is scale-free). It reproduces a smooth
    demonstration to about 1e-6 of its amplitude with 50 functions.

``"lwr"``
    locally weighted regression, one basis function at a time (the paper's method;
    Ijspeert et al. 2013, eq. 2.14): :math:`w_i = \sum_k x_k \psi_i(x_k) s_k /
    \sum_k x_k^2 \psi_i(x_k)`. Each weight is a local average, so neighbouring
    functions blur the shape: about 1e-2 of the amplitude with 50 functions.

Several demonstrations are fitted together, each in its own phase and with its own
start and goal; the primitive's nominal start, goal and duration are their means.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np
from numpy.typing import NDArray

from common.yaml_spec import SPEC_CONFIG
from primitives.basis import BasisFunctions, phase
from primitives.errors import InvalidArgumentError
from primitives.formulation import Formulation, shape_target
from primitives.trajectory import Trajectory

__all__ = (
    "DEFAULT_RIDGE_LAMBDA",
    "REGRESSIONS",
    "Imitation",
    "LearningOptions",
    "Regression",
    "imitate",
)

#: How the weights are fitted (see the module docstring).
Regression = Literal["ridge", "lwr"]

#: All regression names, for messages and command-line choices.
REGRESSIONS: tuple[str, ...] = get_args(Regression)

#: Relative Tikhonov weight: small enough not to bias a smooth fit (1e-6 of the
#: amplitude needs it below ~1e-8), large enough to keep the normal equations of
#: heavily overlapping basis functions well posed.
DEFAULT_RIDGE_LAMBDA: float = 1e-10


@dataclass(frozen=True, slots=True, kw_only=True)
class LearningOptions:
    """How a primitive is learned; stored in the primitive file with the weights.

    Attributes:
        regression: "ridge" or "lwr".
        ridge_lambda: relative Tikhonov weight for "ridge", >= 0.
        n_samples: samples each demonstration is resampled to before fitting
            (``None``: as many as it has; the paper used 100).
        noise: the demonstration noise deviation for the smoothing spline: "auto"
            estimates it per dimension, a number fixes it (0 interpolates).
    """

    __pydantic_config__ = SPEC_CONFIG

    regression: Regression = "ridge"
    ridge_lambda: float = DEFAULT_RIDGE_LAMBDA
    n_samples: int | None = None
    noise: Literal["auto"] | float = "auto"

    def __post_init__(self) -> None:
        if self.regression not in REGRESSIONS:
            raise InvalidArgumentError(
                f"unknown regression {self.regression!r}; valid choices: "
                f"{', '.join(REGRESSIONS)}"
            )
        if not self.ridge_lambda >= 0.0:
            raise InvalidArgumentError(
                f"ridge_lambda must be >= 0, got {self.ridge_lambda}"
            )
        if self.n_samples is not None and self.n_samples < 2:
            raise InvalidArgumentError(f"n_samples must be >= 2, got {self.n_samples}")
        if not isinstance(self.noise, str) and not self.noise >= 0.0:
            raise InvalidArgumentError(
                f"noise must be 'auto' or >= 0, got {self.noise}"
            )


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Imitation:
    """The result of :func:`imitate`.

    Attributes:
        weights: shape ``(n_dims, n_basis)``.
        start: mean demonstrated start, shape ``(n_dims,)``.
        goal: mean demonstrated goal, shape ``(n_dims,)``.
        duration_s: mean demonstrated duration in [s].
    """

    weights: NDArray[np.float64]
    start: NDArray[np.float64]
    goal: NDArray[np.float64]
    duration_s: float


def imitate(
    demos: Sequence[Trajectory],
    *,
    formulation: Formulation,
    basis: BasisFunctions,
    alpha_x: float,
    alpha_y: float,
    beta_y: float,
    options: LearningOptions,
) -> Imitation:
    r"""Fit forcing-term weights to smoothed demonstrations.

    Args:
        demos: demonstrations with positions, velocities and accelerations (from
            :func:`primitives.demonstration.smooth_demonstration`), each starting at
            ``t = 0``, all with the same number of dimensions.
        formulation: "ijspeert" or "hoffmann".
        basis: the basis functions.
        alpha_x: phase decay rate.
        alpha_y: :math:`\alpha_y` (damping :math:`D`).
        beta_y: :math:`\beta_y` (:math:`K = \alpha_y \beta_y`).
        options: regression settings.

    Returns:
        Weights and the mean start, goal and duration.

    Raises:
        InvalidArgumentError: no demonstrations, or their dimensions differ.
    """
    if not demos:
        raise InvalidArgumentError("imitate needs at least one demonstration")
    n_dims = demos[0].n_dims
    if any(d.n_dims != n_dims for d in demos):
        raise InvalidArgumentError("all demonstrations must have the same dimensions")
    stiffness = alpha_y * beta_y
    features: list[NDArray[np.float64]] = []
    targets: list[NDArray[np.float64]] = []
    phases: list[NDArray[np.float64]] = []
    for demo in demos:
        tau = demo.duration_s
        x = phase(demo.t - demo.t[0], tau, alpha_x)
        start, goal = demo.y[0], demo.y[-1]
        force = (
            tau**2 * demo.ydd + alpha_y * tau * demo.yd - stiffness * (goal - demo.y)
        )
        targets.append(
            shape_target(
                formulation,
                force=force,
                x=x,
                start=start,
                goal=goal,
                stiffness=stiffness,
            )
        )
        features.append(basis.design(x))
        phases.append(x)
    design = np.concatenate(features)
    target = np.concatenate(targets)
    if options.regression == "ridge":
        weights = _ridge(design, target, options.ridge_lambda)
    else:
        weights = _lwr(basis, np.concatenate(phases), target)
    return Imitation(
        weights=weights,
        start=np.mean([d.y[0] for d in demos], axis=0),
        goal=np.mean([d.y[-1] for d in demos], axis=0),
        duration_s=float(np.mean([d.duration_s for d in demos])),
    )


def _ridge(
    design: NDArray[np.float64], target: NDArray[np.float64], ridge_lambda: float
) -> NDArray[np.float64]:
    n_basis = design.shape[1]
    scale = float(np.mean(np.sum(design**2, axis=0)))
    # Least squares on the stacked system [A; sqrt(l) I] (QR, not normal equations:
    # overlapping Gaussians make A^T A too ill-conditioned to square).
    stacked = np.concatenate([design, np.sqrt(ridge_lambda * scale) * np.eye(n_basis)])
    rhs = np.concatenate([target, np.zeros((n_basis, target.shape[1]))])
    solution, *_ = np.linalg.lstsq(stacked, rhs, rcond=None)
    return np.ascontiguousarray(solution.T)


def _lwr(
    basis: BasisFunctions, x: NDArray[np.float64], target: NDArray[np.float64]
) -> NDArray[np.float64]:
    # Unnormalised activations: each sample's weight in each local fit matters.
    psi = np.exp(-basis.widths * (x[:, None] - basis.centres) ** 2)
    numerator = (psi * x[:, None]).T @ target
    denominator = (psi * (x**2)[:, None]).sum(axis=0)[:, None]
    safe = np.where(denominator > 0.0, denominator, 1.0)
    return np.ascontiguousarray(np.where(denominator > 0.0, numerator / safe, 0.0).T)
