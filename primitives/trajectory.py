"""Trajectory: positions, velocities and accelerations sampled over time, frozen."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from primitives.errors import InvalidArgumentError

__all__ = ("Trajectory",)


def _frozen_array(value: ArrayLike, name: str, ndim: int) -> NDArray[np.float64]:
    array = np.array(value, dtype=np.float64, copy=True)
    if array.ndim != ndim:
        raise InvalidArgumentError(
            f"Trajectory.{name} must have {ndim} dimension(s), got shape {array.shape}"
        )
    array.setflags(write=False)
    return array


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Trajectory:
    """A motion sampled at increasing times; every array is a read-only copy.

    Attributes:
        t: sample times in [s], shape ``(n_steps,)``, strictly increasing.
        y: positions, shape ``(n_steps, n_dims)``, in the units of each dimension
            ([m] for x, y, z; [rad] for roll, pitch, yaw).
        yd: velocities, shape ``(n_steps, n_dims)``, units per [s].
        ydd: accelerations, shape ``(n_steps, n_dims)``, units per [s^2].
        dims: the dimension names, ``n_dims`` of them, or ``()`` when unnamed.

    Equality is identity (arrays have no single truth value); compare the arrays.

    Raises:
        InvalidArgumentError: shapes disagree, values are not finite, times do not
            increase, or ``dims`` has the wrong length or repeats a name.
    """

    t: NDArray[np.float64]
    y: NDArray[np.float64]
    yd: NDArray[np.float64]
    ydd: NDArray[np.float64]
    dims: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        t = _frozen_array(self.t, "t", 1)
        arrays = {n: _frozen_array(getattr(self, n), n, 2) for n in ("y", "yd", "ydd")}
        for name, array in arrays.items():
            if array.shape[0] != t.shape[0]:
                raise InvalidArgumentError(
                    f"Trajectory.{name} has {array.shape[0]} rows but t has "
                    f"{t.shape[0]} samples"
                )
            if array.shape[1] != arrays["y"].shape[1]:
                raise InvalidArgumentError(
                    f"Trajectory.{name} has {array.shape[1]} columns, y has "
                    f"{arrays['y'].shape[1]}"
                )
            if not np.all(np.isfinite(array)):
                raise InvalidArgumentError(f"Trajectory.{name} has non-finite values")
        if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0.0):
            raise InvalidArgumentError("Trajectory.t must be finite and increasing")
        dims = tuple(self.dims)
        if dims and (len(dims) != arrays["y"].shape[1] or len(set(dims)) != len(dims)):
            raise InvalidArgumentError(
                f"Trajectory.dims {dims} must name each of the "
                f"{arrays['y'].shape[1]} columns once"
            )
        object.__setattr__(self, "t", t)
        for name, array in arrays.items():
            object.__setattr__(self, name, array)
        object.__setattr__(self, "dims", dims)

    @property
    def n_steps(self) -> int:
        """Number of samples."""
        return int(self.t.shape[0])

    @property
    def n_dims(self) -> int:
        """Number of dimensions (columns of ``y``)."""
        return int(self.y.shape[1])

    @property
    def duration_s(self) -> float:
        """Time from the first to the last sample in [s]."""
        return float(self.t[-1] - self.t[0])

    def column(self, dim: str) -> NDArray[np.float64]:
        """Return the positions of one named dimension, shape ``(n_steps,)``.

        Args:
            dim: a name in :attr:`dims`.

        Raises:
            InvalidArgumentError: ``dim`` is not one of :attr:`dims`.
        """
        if dim not in self.dims:
            raise InvalidArgumentError(
                f"no dimension {dim!r}; valid choices: {', '.join(self.dims)}"
            )
        return self.y[:, self.dims.index(dim)]

    def __repr__(self) -> str:
        return (
            f"Trajectory(n_steps={self.n_steps}, dims={self.dims}, "
            f"t=[{self.t[0]:.3f}, {self.t[-1]:.3f}] s)"
        )
