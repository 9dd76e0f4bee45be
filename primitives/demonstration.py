"""Demonstrations: CSV files of timed samples, validated; smoothing and derivatives.

A demonstration file is CSV with the header ``t,<dimension names>`` (the paper
records ``t,x,y,z,roll,pitch,yaw``: the marker board's position [m] and Euler
angles [rad] in the robot's base frame) and one row per sample, time in [s].
Comment lines start with ``#``; those of the form ``# key: value`` before the
header are kept as metadata (``synthetic``, ``frame``, ``description``, ...).

Derivatives are estimated from a quintic smoothing spline whose smoothing is set by
the noise level, estimated from the data's fifth differences: a clean demonstration
is interpolated, a noisy one (a board tracked at ~30 Hz) is smoothed to its noise.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from primitives.errors import DemonstrationError, InvalidArgumentError
from primitives.trajectory import Trajectory

if TYPE_CHECKING:
    from scipy.interpolate import BSpline

__all__ = (
    "ANGLE_DIMS",
    "MIN_SAMPLES",
    "PAPER_DIMS",
    "Demonstration",
    "estimate_noise",
    "load_demonstration",
    "smooth_demonstration",
    "write_trajectory_csv",
)

#: The columns the paper records: position [m] and Euler angles [rad].
PAPER_DIMS: tuple[str, ...] = ("x", "y", "z", "roll", "pitch", "yaw")

#: Columns holding angles: a jump of more than pi between samples is a wrap.
ANGLE_DIMS: frozenset[str] = frozenset({"roll", "pitch", "yaw"})

#: Fewest samples a demonstration may have: the quintic spline needs six, and
#: fewer than ten cannot separate a motion from its noise.
MIN_SAMPLES: int = 10

# Spline degree: quintic, so the acceleration is twice differentiable.
_SPLINE_DEGREE = 5
# Differences of this order estimate the noise: a smooth motion contributes
# O(dt**5) to them, white noise sqrt(C(10, 5)) = 15.9 times its deviation.
_NOISE_DIFF_ORDER = 5
# Noise below this fraction of a signal's range is treated as none: the spline
# then interpolates (its error is below that level anyway).
_NEGLIGIBLE_NOISE = 1e-7
# Third differences beyond this many robust deviations are clipped (outliers).
_CLIP = 5.0
# Median absolute deviation of a standard normal variable.
_MAD_NORMAL = 0.6744897501960817

_HEADER_FIX = "The first line after any '#' comments must be the header t,x,y,z,..."


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Demonstration:
    """One recorded motion, as read from a file.

    Attributes:
        t: sample times in [s], shape ``(n,)``, strictly increasing.
        y: samples, shape ``(n, n_dims)``.
        dims: column names, ``n_dims`` of them.
        source: the file it was read from, if any.
        metadata: ``# key: value`` comments from the top of the file.
    """

    t: NDArray[np.float64]
    y: NDArray[np.float64]
    dims: tuple[str, ...]
    source: str | None = None
    metadata: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        t = np.array(self.t, dtype=np.float64)
        y = np.array(self.y, dtype=np.float64)
        if t.ndim != 1 or y.ndim != 2 or y.shape != (t.size, len(self.dims)):
            raise InvalidArgumentError(
                f"a demonstration needs t (n,) and y (n, {len(self.dims)}), got "
                f"{t.shape} and {y.shape}"
            )
        t.setflags(write=False)
        y.setflags(write=False)
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "dims", tuple(self.dims))
        object.__setattr__(self, "metadata", MappingProxyType(dict(self.metadata)))

    @property
    def synthetic(self) -> bool:
        """Whether the file says it was generated rather than recorded."""
        return self.metadata.get("synthetic", "").strip().lower() in {"true", "yes"}

    def select(self, dims: Sequence[str]) -> Demonstration:
        """Return the demonstration restricted to ``dims``, in that order.

        Raises:
            DemonstrationError: a name is not a column of this demonstration.
        """
        missing = [d for d in dims if d not in self.dims]
        if missing:
            raise DemonstrationError(
                f"missing column(s) {', '.join(missing)}",
                source=self.source,
                line=1,
                choices=self.dims,
                fix=f"Record the header t,{','.join(dims)}",
            )
        index = [self.dims.index(d) for d in dims]
        return Demonstration(
            t=self.t,
            y=self.y[:, index],
            dims=tuple(dims),
            source=self.source,
            metadata=self.metadata,
        )


def load_demonstration(
    path: str | Path, *, dims: Sequence[str] | None = None
) -> Demonstration:
    """Read and validate a demonstration CSV.

    Args:
        path: the file.
        dims: columns that must be present; the result holds only these, in this
            order. ``None`` keeps every column after ``t``.

    Returns:
        The demonstration.

    Raises:
        DemonstrationError: the file is missing or empty, the header is not
            ``t,...`` or lacks a column of ``dims``, a row has the wrong number of
            fields, a value is not a finite number, time does not increase, an
            angle wraps, or there are fewer than :data:`MIN_SAMPLES` rows. The
            message gives the file, the line and the fix.
    """
    path = Path(path)
    if not path.is_file():
        raise DemonstrationError(
            "demonstration file not found",
            source=path,
            fix="Check the path; it is resolved from the current directory",
        )
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise DemonstrationError(
            f"cannot read demonstration: {exc}", source=path
        ) from exc

    metadata: dict[str, str] = {}
    header: list[str] | None = None
    header_line = 0
    times: list[float] = []
    rows: list[list[float]] = []
    row_lines: list[int] = []
    for number, raw in enumerate(lines, start=1):
        text = raw.strip()
        if not text:
            continue
        if text.startswith("#"):
            key, sep, value = text[1:].partition(":")
            if header is None and sep and key.strip():
                metadata[key.strip()] = value.strip()
            continue
        fields = [f.strip() for f in text.split(",")]
        if header is None:
            header, header_line = fields, number
            _check_header(header, path, number)
            continue
        if len(fields) != len(header):
            raise DemonstrationError(
                f"row has {len(fields)} fields, the header has {len(header)}",
                source=path,
                line=number,
                fix=f"Write one value per column of {','.join(header)}",
            )
        values = [
            _parse_value(v, name, path, number)
            for v, name in zip(fields, header, strict=True)
        ]
        if times and values[0] <= times[-1]:
            raise DemonstrationError(
                f"time t = {values[0]!r} is not after the previous sample's "
                f"t = {times[-1]!r}",
                source=path,
                line=number,
                fix="Sort the rows by time and drop repeated samples",
            )
        times.append(values[0])
        rows.append(values[1:])
        row_lines.append(number)

    if header is None:
        raise DemonstrationError(
            "demonstration file is empty",
            source=path,
            fix="Record a demonstration: a header t,x,y,z,roll,pitch,yaw and one "
            "row per sample",
        )
    if len(rows) < MIN_SAMPLES:
        raise DemonstrationError(
            f"demonstration has {len(rows)} sample(s); at least {MIN_SAMPLES} are "
            "needed",
            source=path,
            line=header_line,
            fix="Record a longer demonstration or sample it faster",
        )
    names = tuple(header[1:])
    y = np.array(rows, dtype=np.float64)
    for column, name in enumerate(names):
        if name not in ANGLE_DIMS:
            continue
        jumps = np.flatnonzero(np.abs(np.diff(y[:, column])) > math.pi)
        if jumps.size:
            raise DemonstrationError(
                f"angle {name!r} jumps by more than pi between two samples (a wrap "
                "at +-pi)",
                source=path,
                line=row_lines[int(jumps[0]) + 1],
                fix="Unwrap the angles before saving (numpy.unwrap)",
            )
    demo = Demonstration(
        t=np.array(times), y=y, dims=names, source=str(path), metadata=metadata
    )
    return demo if dims is None else demo.select(dims)


def _check_header(header: list[str], path: Path, line: int) -> None:
    if header[0] != "t":
        raise DemonstrationError(
            f"the first column is {header[0]!r}, not 't'",
            source=path,
            line=line,
            fix=_HEADER_FIX,
        )
    if len(header) < 2:
        raise DemonstrationError(
            "the header names no dimension after 't'",
            source=path,
            line=line,
            fix=_HEADER_FIX,
        )
    seen: set[str] = set()
    for name in header:
        if not name or name in seen:
            raise DemonstrationError(
                f"column name {name!r} is empty or repeated",
                source=path,
                line=line,
                fix="Give every column a distinct name",
            )
        seen.add(name)


#: The largest magnitude of any demonstration value [m, rad or s]: a room is a few
#: metres, a recording minutes; 1e300 would overflow the smoothing spline.
_MAX_VALUE = 1e5


def _parse_value(text: str, column: str, path: Path, line: int) -> float:
    try:
        value = float(text)
    except ValueError:
        raise DemonstrationError(
            f"column {column!r} holds {text!r}, not a number",
            source=path,
            line=line,
            fix="Write decimal numbers (a '.' as the decimal point)",
        ) from None
    if not math.isfinite(value):
        raise DemonstrationError(
            f"column {column!r} is {text} (not finite)",
            source=path,
            line=line,
            fix="Drop the sample or re-record it (the tracker lost the board?)",
        )
    if abs(value) > _MAX_VALUE:
        raise DemonstrationError(
            f"column {column!r} is {text}, beyond +-{_MAX_VALUE:g} (positions are "
            "in metres, angles in radians, times in seconds)",
            source=path,
            line=line,
            fix="Check the units of the file",
        )
    return value


def estimate_noise(y: ArrayLike) -> NDArray[np.float64]:
    """Estimate the standard deviation of white noise on a smooth signal.

    Uses fifth differences, to which a smooth motion hardly contributes: their
    root mean square after clipping at five robust (median-absolute-deviation)
    standard deviations, so that a few tracking outliers do not dominate. The
    estimate is within 9 % (one standard deviation) for 180 samples.

    Args:
        y: samples (roughly evenly spaced), shape ``(n, n_dims)``, ``n >= 6``.

    Returns:
        The noise deviation per dimension, shape ``(n_dims,)``, in its units.
    """
    diffs = np.diff(np.asarray(y, dtype=np.float64), n=_NOISE_DIFF_ORDER, axis=0)
    gain = math.sqrt(math.comb(2 * _NOISE_DIFF_ORDER, _NOISE_DIFF_ORDER))
    centre = np.median(diffs, axis=0)
    robust = np.median(np.abs(diffs - centre), axis=0) / _MAD_NORMAL
    clipped = np.clip(diffs, centre - _CLIP * robust, centre + _CLIP * robust)
    return np.asarray(np.sqrt(np.mean(clipped**2, axis=0)) / gain)


def smooth_demonstration(
    t: ArrayLike,
    y: ArrayLike,
    *,
    n_samples: int | None = None,
    noise: Literal["auto"] | float | ArrayLike = "auto",
    dims: Sequence[str] = (),
) -> Trajectory:
    """Fit a smoothing spline, resample it evenly and differentiate it.

    Each dimension gets a quintic spline whose residual sum of squares is
    ``(n + sqrt(2 n)) * noise**2`` (the upper end of the FITPACK criterion),
    fitted to the samples mirrored about both ends (a demonstration starts and
    ends at rest): zero noise interpolates.

    Args:
        t: sample times in [s], shape ``(n,)``, increasing, ``n >= MIN_SAMPLES``.
        y: samples, shape ``(n, n_dims)``.
        n_samples: samples of the result (default: ``n``).
        noise: the noise deviation: "auto" (:func:`estimate_noise`), one value for
            every dimension, or one per dimension, in each dimension's units.
        dims: names for the result.

    Returns:
        Positions, velocities and accelerations at ``n_samples`` even times from 0
        to ``t[-1] - t[0]``.

    Raises:
        InvalidArgumentError: bad shapes, too few samples, or negative noise.
    """
    t = np.asarray(t, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    if t.ndim != 1 or y.ndim != 2 or y.shape[0] != t.size:
        raise InvalidArgumentError(
            f"need t (n,) and y (n, n_dims), got {t.shape} and {y.shape}"
        )
    if t.size < MIN_SAMPLES:
        raise InvalidArgumentError(
            f"need at least {MIN_SAMPLES} samples to learn from, got {t.size}"
        )
    if np.any(np.diff(t) <= 0.0) or not (
        np.all(np.isfinite(t)) and np.all(np.isfinite(y))
    ):
        raise InvalidArgumentError("t must increase and t, y must be finite")
    sigma = (
        estimate_noise(y)
        if isinstance(noise, str)
        else np.broadcast_to(np.asarray(noise, dtype=np.float64), (y.shape[1],))
    )
    if np.any(sigma < 0.0):
        raise InvalidArgumentError(f"noise must be >= 0, got {sigma}")
    n_out = t.size if n_samples is None else int(n_samples)
    if n_out < 2:
        raise InvalidArgumentError(f"n_samples must be >= 2, got {n_out}")
    times = t - t[0]
    grid = np.linspace(0.0, times[-1], n_out)
    # Mirror the samples about both ends (a demonstration starts and ends at rest,
    # as a DMP does): the spline then has no free end to wiggle at.
    pad = max(_SPLINE_DEGREE + 1, t.size // 4)
    pad = min(pad, t.size - 1)
    padded_t = np.concatenate(
        [-times[pad:0:-1], times, 2.0 * times[-1] - times[-2 : -pad - 2 : -1]]
    )
    padded_y = np.concatenate([y[pad:0:-1], y, y[-2 : -pad - 2 : -1]])
    columns = []
    for d in range(y.shape[1]):
        spline = _spline(padded_t, padded_y[:, d], float(sigma[d]))
        columns.append((spline(grid), spline(grid, 1), spline(grid, 2)))
    return Trajectory(
        t=grid,
        y=np.stack([c[0] for c in columns], axis=1),
        yd=np.stack([c[1] for c in columns], axis=1),
        ydd=np.stack([c[2] for c in columns], axis=1),
        dims=tuple(dims),
    )


def _spline(t: NDArray[np.float64], y: NDArray[np.float64], sigma: float) -> BSpline:
    """Quintic spline through ``y`` with residual ``n * sigma**2``."""
    # Imported here: scipy.interpolate costs ~0.5 s, paid only when learning.
    from scipy.interpolate import BSpline, splrep

    span = float(np.ptp(y))
    if sigma <= _NEGLIGIBLE_NOISE * span or span == 0.0:
        # A clean (or constant) signal, whose fifth differences are the motion's,
        # not noise: interpolate. FITPACK is slow, or fails, to place knots for a
        # residual target this close to zero.
        sigma = 0.0
    # The upper end of FITPACK's recommended range n +- sqrt(2 n): rather smooth
    # a little of the motion away than fit the noise.
    smoothing = float((t.size + math.sqrt(2.0 * t.size)) * sigma**2)
    # FITPACK's Fortran splrep (five times faster than scipy's Python make_splrep
    # here). It warns when it stops at its iteration limit short of the target
    # residual; the spline it returns then is still the best it found.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        knots, coefficients, degree = splrep(t, y, k=_SPLINE_DEGREE, s=smoothing)
    return BSpline(knots, coefficients, degree)


def write_trajectory_csv(
    trajectory: Trajectory,
    path: str | Path,
    *,
    metadata: Mapping[str, str] | None = None,
) -> Path:
    """Write positions as CSV rows ``t,<dims>``, readable by :func:`load_demonstration`.

    Args:
        trajectory: a trajectory with named dimensions.
        path: the file to write (parent directories are created).
        metadata: ``# key: value`` lines written before the header.

    Returns:
        The path written.

    Raises:
        InvalidArgumentError: the trajectory's dimensions are unnamed.
    """
    if not trajectory.dims:
        raise InvalidArgumentError("name the trajectory's dimensions to write a CSV")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = [f"# {key}: {value}" for key, value in (metadata or {}).items()]
    lines.append(",".join(("t", *trajectory.dims)))
    for time, row in zip(trajectory.t, trajectory.y, strict=True):
        lines.append(",".join(repr(float(v)) for v in (time, *row)))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
