r"""DMP: a discrete dynamic movement primitive, learned from demonstration.

One transformation system per dimension (the paper's eq. 1), a shared phase, and a
forcing term from Gaussian basis functions in the phase (eq. 6, 7), in one of two
formulations (:mod:`primitives.formulation`). A :class:`DMP` is an immutable model:
:meth:`DMP.rollout` computes a whole motion; :class:`primitives.stepper.DMPStepper`
advances it one control step at a time, and :mod:`primitives.primitive_file` reads
and writes it (both import this module; it imports neither, so there is no cycle).

Without coupling the rollout is exact up to the input's cubic interpolation over a
step (:mod:`primitives._hold`): relative error ~1e-8 at dt = 10 ms, no Python loop.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from primitives._hold import discretise, integrate
from primitives.basis import DEFAULT_ALPHA_X, BasisFunctions, WidthRule, phase
from primitives.demonstration import smooth_demonstration
from primitives.end_blend import EndCorrection
from primitives.errors import InvalidArgumentError, UnknownNameError
from primitives.formulation import FORMULATIONS, Formulation, forcing_input
from primitives.learning import LearningOptions, imitate
from primitives.provenance import Provenance
from primitives.trajectory import Trajectory

__all__ = (
    "DEFAULT_ALPHA_Y",
    "DEFAULT_DT_S",
    "DEFAULT_FRAME",
    "DEFAULT_N_BASIS",
    "DMP",
    "rollout",
)

#: Transformation-system gain (the paper's alpha_y; beta_y = alpha_y / 4 makes it
#: critically damped).
DEFAULT_ALPHA_Y: float = 25.0

#: Basis functions per dimension: enough for 1e-5 reproduction of a smooth motion.
DEFAULT_N_BASIS: int = 50

#: Rollout step when none is given: the whole-body server's 100 Hz.
DEFAULT_DT_S: float = 0.01

#: The robot's base frame (x forward, y left, z up; HSR ``base_footprint``).
DEFAULT_FRAME: str = "base_footprint"

# Longest rollout, in samples, before it is refused as a mistake (~800 MB).
_MAX_SAMPLES = 10_000_000


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class DMP:
    r"""A learned movement primitive over named dimensions; immutable.

    Attributes:
        dims: dimension names, e.g. ``("x", "y", "z", "roll", "pitch", "yaw")``.
        frame: the frame the positions are expressed in.
        formulation: "ijspeert" (the paper's eq. 6) or "hoffmann".
        alpha_x: phase decay rate [1].
        alpha_y: transformation-system gain :math:`\alpha_y` [1].
        beta_y: :math:`\beta_y` [1].
        basis: the basis functions (centres and widths).
        weights: shape ``(n_dims, n_basis)``; for "hoffmann" in each dimension's
            units, for "ijspeert" relative to :math:`g - y_0`.
        start: the demonstrated start, shape ``(n_dims,)``.
        goal: the demonstrated goal, shape ``(n_dims,)``.
        duration_s: the demonstrated duration :math:`\tau` in [s].
        learning: how it was learned, if it was.
        provenance: where it came from, if known.

    Raises:
        InvalidArgumentError: inconsistent shapes, non-finite values, repeated
            dimension names or an unknown formulation.
    """

    dims: tuple[str, ...]
    frame: str
    formulation: Formulation
    alpha_x: float
    alpha_y: float
    beta_y: float
    basis: BasisFunctions
    weights: NDArray[np.float64]
    start: NDArray[np.float64]
    goal: NDArray[np.float64]
    duration_s: float
    learning: LearningOptions | None = None
    provenance: Provenance | None = None

    def __post_init__(self) -> None:
        dims = tuple(self.dims)
        n_dims = len(dims)
        if n_dims == 0 or len(set(dims)) != n_dims:
            raise InvalidArgumentError(f"dims must be distinct names, got {dims}")
        if self.formulation not in FORMULATIONS:
            raise InvalidArgumentError(
                f"unknown formulation {self.formulation!r}; valid choices: "
                f"{', '.join(FORMULATIONS)}"
            )
        for name in ("alpha_x", "alpha_y", "beta_y", "duration_s"):
            value = float(getattr(self, name))
            if not (math.isfinite(value) and value > 0.0):
                raise InvalidArgumentError(
                    f"{name} must be finite and > 0, got {value}"
                )
            object.__setattr__(self, name, value)
        weights = _frozen(self.weights, (n_dims, self.basis.n_basis), "weights")
        object.__setattr__(self, "weights", weights)
        object.__setattr__(self, "start", _frozen(self.start, (n_dims,), "start"))
        object.__setattr__(self, "goal", _frozen(self.goal, (n_dims,), "goal"))
        object.__setattr__(self, "dims", dims)

    # ----------------------------------------------------------------- learning
    @classmethod
    def learn(
        cls,
        t: ArrayLike | Sequence[ArrayLike],
        y: ArrayLike | Sequence[ArrayLike],
        *,
        n_basis: int = DEFAULT_N_BASIS,
        formulation: Formulation = "hoffmann",
        dims: Sequence[str] | None = None,
        frame: str = DEFAULT_FRAME,
        alpha_x: float = DEFAULT_ALPHA_X,
        alpha_y: float = DEFAULT_ALPHA_Y,
        beta_y: float | None = None,
        width_rule: WidthRule = "overlap",
        learning: LearningOptions | None = None,
        provenance: Provenance | None = None,
    ) -> DMP:
        """Learn a primitive from one or several demonstrations.

        Each demonstration is smoothed and differentiated
        (:func:`primitives.demonstration.smooth_demonstration`), resampled evenly,
        and the weights are fitted (:func:`primitives.learning.imitate`).

        Args:
            t: sample times in [s], shape ``(n,)``, or a list of such arrays (one
                per demonstration; lengths may differ).
            y: samples, shape ``(n, n_dims)``, or a list matching ``t``.
            n_basis: basis functions per dimension (the paper used 150).
            formulation: "hoffmann" (default: keeps the shape for any start and
                goal) or "ijspeert" (the paper's eq. 6).
            dims: dimension names (default ``d0, d1, ...``).
            frame: the frame of the samples.
            alpha_x: phase decay rate (the paper's code used 1.0).
            alpha_y: transformation-system gain.
            beta_y: default ``alpha_y / 4`` (critical damping).
            width_rule: how basis widths are chosen ("overlap" or "paper").
            learning: regression and smoothing settings.
            provenance: where the demonstrations came from.

        Returns:
            The learned primitive.

        Raises:
            InvalidArgumentError: shapes disagree, fewer than
                :data:`primitives.demonstration.MIN_SAMPLES` samples, non-finite or
                non-increasing times, or a bad parameter.
        """
        options = learning if learning is not None else LearningOptions()
        beta = alpha_y / 4.0 if beta_y is None else beta_y
        times, samples = _as_demonstrations(t, y)
        n_dims = samples[0].shape[1]
        names = (
            tuple(dims) if dims is not None else tuple(f"d{i}" for i in range(n_dims))
        )
        if len(names) != n_dims:
            raise InvalidArgumentError(
                f"dims names {len(names)} dimension(s), the samples have {n_dims}"
            )
        smoothed = [
            smooth_demonstration(
                ti, yi, n_samples=options.n_samples, noise=options.noise
            )
            for ti, yi in zip(times, samples, strict=True)
        ]
        basis = BasisFunctions.make(n_basis, alpha_x, width_rule)
        result = imitate(
            smoothed,
            formulation=formulation,
            basis=basis,
            alpha_x=alpha_x,
            alpha_y=alpha_y,
            beta_y=beta,
            options=options,
        )
        return cls(
            dims=names,
            frame=frame,
            formulation=formulation,
            alpha_x=alpha_x,
            alpha_y=alpha_y,
            beta_y=beta,
            basis=basis,
            weights=result.weights,
            start=result.start,
            goal=result.goal,
            duration_s=result.duration_s,
            learning=options,
            provenance=provenance,
        )

    # ---------------------------------------------------------------- execution
    @property
    def n_dims(self) -> int:
        """Number of dimensions."""
        return len(self.dims)

    @property
    def n_basis(self) -> int:
        """Number of basis functions per dimension."""
        return self.basis.n_basis

    @property
    def stiffness(self) -> float:
        r""":math:`K = \alpha_y \beta_y`."""
        return self.alpha_y * self.beta_y

    def rollout(
        self,
        start: ArrayLike | None = None,
        goal: ArrayLike | None = None,
        duration: float | None = None,
        dt: float | None = None,
        *,
        horizon_s: float | None = None,
        end_at_goal: bool = True,
    ) -> Trajectory:
        r"""Compute the whole motion from ``start`` to ``goal``.

        With an external coupling term the motion must be stepped instead:
        :func:`primitives.stepper.coupled_rollout`.

        Args:
            start: start position ``(n_dims,)`` (default: the demonstrated one).
            goal: goal position ``(n_dims,)`` (default: the demonstrated one).
            duration: :math:`\tau` in [s] (default: the demonstrated duration);
                ``2 * T`` plays the motion at half speed.
            dt: sample spacing in [s] (default :data:`DEFAULT_DT_S`).
            horizon_s: how long to compute in [s] (default ``duration``); samples
                are at ``k * dt`` up to and including ``horizon_s``.
            end_at_goal: add the correction that ends the motion at ``goal``, at
                rest, at ``duration`` (:mod:`primitives.end_blend`); ``False``
                gives the transformation system's own output, which is still
                short of the goal there.

        Returns:
            The trajectory, starting at ``t = 0`` at rest.

        Raises:
            InvalidArgumentError: a shape is wrong, a value not finite, or a time
                not positive.
        """
        return rollout(
            self,
            start=self.start if start is None else start,
            goal=self.goal if goal is None else goal,
            duration_s=self.duration_s if duration is None else duration,
            dt_s=DEFAULT_DT_S if dt is None else dt,
            horizon_s=horizon_s,
            end_at_goal=end_at_goal,
        )

    def subset(self, dims: Sequence[str]) -> DMP:
        """Return the primitive over some of the dimensions, in the given order.

        The demonstrations are 6-D; the whole-body server controls the position:
        ``dmp.subset(("x", "y", "z"))``. Dimensions are independent given the
        phase, so the subset moves exactly as those dimensions of the whole.

        Args:
            dims: names from :attr:`dims`, each at most once.

        Returns:
            The reduced primitive (same parameters and provenance).

        Raises:
            UnknownNameError: a name is not one of :attr:`dims`.
            InvalidArgumentError: no names, or a name repeated.
        """
        names = tuple(dims)
        for name in names:
            if name not in self.dims:
                raise UnknownNameError("dimension", name, self.dims)
        if not names or len(set(names)) != len(names):
            raise InvalidArgumentError(f"subset needs distinct names, got {names}")
        index = [self.dims.index(n) for n in names]
        return dataclasses.replace(
            self,
            dims=names,
            weights=self.weights[index],
            start=self.start[index],
            goal=self.goal[index],
        )

    def with_provenance(self, provenance: Provenance) -> DMP:
        """Return a copy with ``provenance`` replaced."""
        return dataclasses.replace(self, provenance=provenance)

    def __repr__(self) -> str:
        return (
            f"DMP(dims={self.dims}, formulation={self.formulation!r}, "
            f"n_basis={self.n_basis}, duration_s={self.duration_s:.3g}, "
            f"frame={self.frame!r})"
        )


def rollout(
    dmp: DMP,
    *,
    start: ArrayLike,
    goal: ArrayLike,
    duration_s: float,
    dt_s: float,
    horizon_s: float | None = None,
    end_at_goal: bool = True,
) -> Trajectory:
    r"""Compute a motion of ``dmp`` (see :meth:`DMP.rollout`); pure.

    Args:
        dmp: the primitive.
        start: start position ``(n_dims,)``.
        goal: goal position ``(n_dims,)``.
        duration_s: :math:`\tau` in [s], > 0.
        dt_s: sample spacing in [s], > 0.
        horizon_s: computed time in [s] (default ``duration_s``).
        end_at_goal: end at ``goal``, at rest, at ``duration_s``.

    Returns:
        The trajectory.

    Raises:
        InvalidArgumentError: a shape is wrong, a value not finite, or a time not
            positive, or the rollout would have more than ten million samples.
    """
    y0 = _vector(start, dmp.n_dims, "start")
    g = _vector(goal, dmp.n_dims, "goal")
    tau = _positive(duration_s, "duration")
    dt = _positive(dt_s, "dt")
    horizon = tau if horizon_s is None else _positive(horizon_s, "horizon_s")
    n_steps = math.floor(horizon / dt + 1e-9) + 1
    if n_steps > _MAX_SAMPLES:
        raise InvalidArgumentError(
            f"a rollout of {horizon} s at dt = {dt} s has {n_steps} samples; "
            f"at most {_MAX_SAMPLES} are allowed"
        )
    t: NDArray[np.float64] = np.arange(n_steps, dtype=np.float64) * dt
    y, yd, ydd = _integrate(dmp, y0, g, tau, t)
    if end_at_goal:
        y_end, yd_end = _state_at_end(dmp, y0=y0, g=g, tau=tau, dt=dt, t=t, y=y, yd=yd)
        fix = EndCorrection(g, y_end, yd_end, tau)
        y, yd, corrected = fix.apply(t / tau, 1.0 / tau, y, yd, ydd)
        assert corrected is not None
        ydd = corrected
    return Trajectory(t=t, y=y, yd=yd, ydd=ydd, dims=dmp.dims)


def _integrate(
    dmp: DMP,
    y0: NDArray[np.float64],
    g: NDArray[np.float64],
    tau: float,
    t: NDArray[np.float64],
    *,
    state: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """The transformation system on the uniform grid ``t``: y, yd, ydd.

    ``state`` is the position and velocity at ``t[0]`` (default: at rest at
    ``y0``, for a grid from 0).
    """
    x = phase(t, tau, dmp.alpha_x)
    s, ds_dx = dmp.basis.shape(x, dmp.weights)
    k = dmp.stiffness
    u, du_dx = forcing_input(
        dmp.formulation, s=s, ds_dx=ds_dx, x=x, start=y0, goal=g, stiffness=k
    )
    w = k * g + u
    wd = du_dx * (-dmp.alpha_x / tau * x)[:, None]
    first_y, first_yd = (y0, np.zeros_like(y0)) if state is None else state
    if t.size == 1:
        y, yd = first_y[None, :].copy(), first_yd[None, :].copy()
    else:
        disc = discretise(k, dmp.alpha_y, tau, float(t[1] - t[0]))
        y, yd = integrate(disc, first_y, first_yd, w, wd)
    ydd = (w - k * y - dmp.alpha_y * tau * yd) / tau**2
    return y, yd, ydd


def _state_at_end(
    dmp: DMP,
    *,
    y0: NDArray[np.float64],
    g: NDArray[np.float64],
    tau: float,
    dt: float,
    t: NDArray[np.float64],
    y: NDArray[np.float64],
    yd: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The transformation system's position and velocity at ``tau``.

    Steps of ``dt`` to the last sample at or before ``tau``, then one shorter step
    onto it (as :class:`primitives.stepper.DMPStepper` predicts it).
    """
    k_last = math.floor(tau / dt + 1e-9)
    if k_last < t.size:
        y_k, yd_k = y[k_last], yd[k_last]
    else:
        grid = np.arange(k_last + 1, dtype=np.float64) * dt
        y_grid, yd_grid, _ = _integrate(dmp, y0, g, tau, grid)
        y_k, yd_k = y_grid[-1], yd_grid[-1]
    rest = tau - k_last * dt
    if rest <= 1e-9 * tau:
        return y_k, yd_k
    pair = np.array([k_last * dt, tau])
    y_pair, yd_pair, _ = _integrate(dmp, y0, g, tau, pair, state=(y_k, yd_k))
    return y_pair[-1], yd_pair[-1]


def _as_demonstrations(
    t: ArrayLike | Sequence[ArrayLike], y: ArrayLike | Sequence[ArrayLike]
) -> tuple[list[NDArray[np.float64]], list[NDArray[np.float64]]]:
    """Normalise one demonstration or a list of them into two lists of arrays."""
    if isinstance(t, (list, tuple)) and len(t) > 0 and np.ndim(t[0]) == 1:
        if not isinstance(y, (list, tuple)) or len(y) != len(t):
            raise InvalidArgumentError(
                "with a list of time arrays, y must be a list of the same length"
            )
        times = [np.asarray(ti, dtype=np.float64) for ti in t]
        samples = [np.asarray(yi, dtype=np.float64) for yi in y]
    else:
        times = [np.asarray(t, dtype=np.float64)]
        samples = [np.asarray(y, dtype=np.float64)]
    samples = [s[:, None] if s.ndim == 1 else s for s in samples]
    for ti, yi in zip(times, samples, strict=True):
        if ti.ndim != 1 or yi.ndim != 2 or yi.shape[0] != ti.shape[0]:
            raise InvalidArgumentError(
                f"a demonstration needs t (n,) and y (n, n_dims), got {ti.shape} "
                f"and {yi.shape}"
            )
    if len({s.shape[1] for s in samples}) != 1:
        raise InvalidArgumentError("all demonstrations must have the same dimensions")
    return times, samples


def _frozen(value: ArrayLike, shape: tuple[int, ...], name: str) -> NDArray[np.float64]:
    array = np.array(value, dtype=np.float64, copy=True)
    if array.shape != shape:
        raise InvalidArgumentError(f"{name} must have shape {shape}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise InvalidArgumentError(f"{name} must be finite")
    array.setflags(write=False)
    return array


def _vector(value: ArrayLike, n: int, name: str) -> NDArray[np.float64]:
    array = np.asarray(value, dtype=np.float64)
    if array.shape != (n,) or not np.all(np.isfinite(array)):
        raise InvalidArgumentError(
            f"{name} must be {n} finite numbers, got shape {array.shape}"
        )
    return array


def _positive(value: float, name: str) -> float:
    number = float(value)
    if not (math.isfinite(number) and number > 0.0):
        raise InvalidArgumentError(f"{name} must be finite and > 0, got {value}")
    return number
