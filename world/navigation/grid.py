"""An occupancy grid of a room's floor, for planning the base's paths.

The grid lies in the world (odometry) frame's x-y plane. Cell ``(ix, iy)`` is the
square ``[x0 + ix * r, x0 + (ix + 1) * r) x [y0 + iy * r, y0 + (iy + 1) * r)`` with
``(x0, y0) = origin_xy_m`` the outer corner of cell ``(0, 0)`` and ``r`` the
resolution; arrays over the grid are indexed ``[ix, iy]`` (the first index runs
along world x, the second along world y; not image rows and columns).

A cell's *clearance* is the distance from its centre to the centre of the nearest
occupied cell (0 on occupied cells). Furniture is rasterised conservatively (every
cell it overlaps is occupied), so the true distance from a point of a cell to the
furniture is at least the cell's clearance minus ``sqrt(2) * r`` (at least the
clearance minus ``r / sqrt(2)`` at the cell's centre): a planner's margin should
cover a cell or so.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.ndimage import distance_transform_edt

__all__ = ("Bounds", "Footprint", "OccupancyGrid")

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

#: Room bounds ``((x_min, y_min), (x_max, y_max))`` in the world frame [m].
Bounds = tuple[tuple[float, float], tuple[float, float]]

#: Cells the largest grid may hold (a 100 m x 100 m floor at 0.05 m).
_MAX_CELLS = 4_000_000

#: A footprint overlapping a cell by less than this only touches it [m].
_TOUCH_M = 1e-9

#: Offset (as a fraction of the resolution) at which the cells around a point
#: where a segment crosses a grid line are looked up.
_NUDGE = 1e-6


@dataclass(frozen=True, slots=True, kw_only=True)
class Footprint:
    """A piece of furniture's outline on the floor: an oriented rectangle.

    Attributes:
        center_xy_m: world position of the rectangle's centre [m].
        size_m: side lengths (along the piece's own x, along its own y) [m].
        yaw_rad: world yaw of the piece's x axis [rad].
        name: what the piece is, for messages.
    """

    center_xy_m: tuple[float, float]
    size_m: tuple[float, float]
    yaw_rad: float = 0.0
    name: str = ""

    def __post_init__(self) -> None:
        """Validate the numbers and store them as floats."""
        center = tuple(float(v) for v in self.center_xy_m)
        size = tuple(float(v) for v in self.size_m)
        if len(center) != 2 or not all(math.isfinite(v) for v in center):
            raise ValueError(f"center_xy_m must be 2 finite numbers, got {center}")
        if len(size) != 2 or not all(math.isfinite(v) and v > 0.0 for v in size):
            raise ValueError(f"size_m must be 2 positive numbers, got {size}")
        if not math.isfinite(self.yaw_rad):
            raise ValueError(f"yaw_rad must be finite, got {self.yaw_rad}")
        object.__setattr__(self, "center_xy_m", center)
        object.__setattr__(self, "size_m", size)
        object.__setattr__(self, "yaw_rad", float(self.yaw_rad))


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class OccupancyGrid:
    """A 2-D grid map of the floor in the world frame (see the module docstring).

    The arrays are stored read-only; methods that change the map return a new grid.

    Attributes:
        origin_xy_m: world position of the outer corner of cell ``(0, 0)``, (2,) [m].
        resolution_m: side of a (square) cell [m].
        occupied: ``True`` where the cell is occupied, shape ``(nx, ny)``, indexed
            ``[ix, iy]`` (ix along world x).
    """

    origin_xy_m: FloatArray
    resolution_m: float = 0.05
    occupied: BoolArray
    _clearance: FloatArray | None = field(
        default=None, init=False, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        """Validate shapes and ranges; store read-only copies of the arrays."""
        origin = np.array(self.origin_xy_m, dtype=np.float64).reshape(-1)
        if origin.shape != (2,) or not np.all(np.isfinite(origin)):
            raise ValueError(f"origin_xy_m must be 2 finite numbers, got {origin}")
        if not (math.isfinite(self.resolution_m) and self.resolution_m > 0.0):
            raise ValueError(
                f"resolution_m must be a positive number, got {self.resolution_m}"
            )
        occupied = np.array(self.occupied, dtype=np.bool_)
        if occupied.ndim != 2 or min(occupied.shape) < 1:
            raise ValueError(
                f"occupied must be a non-empty 2-D array, got shape {occupied.shape}"
            )
        if occupied.size > _MAX_CELLS:
            raise ValueError(
                f"the grid has {occupied.size} cells, more than {_MAX_CELLS}: "
                "use a coarser resolution"
            )
        origin.setflags(write=False)
        occupied.setflags(write=False)
        object.__setattr__(self, "origin_xy_m", origin)
        object.__setattr__(self, "resolution_m", float(self.resolution_m))
        object.__setattr__(self, "occupied", occupied)

    @classmethod
    def from_footprints(
        cls,
        footprints: Iterable[Footprint],
        bounds_xy_m: Bounds,
        resolution_m: float = 0.05,
    ) -> OccupancyGrid:
        """Rasterise furniture footprints in a rectangular room.

        The grid covers the bounds and one ring of cells around them. A cell is
        occupied when a footprint overlaps any part of it (more than its edge),
        or when any part of it is outside the bounds (the room's walls).

        Args:
            footprints: the furniture's outlines.
            bounds_xy_m: the room's inside, ``((x_min, y_min), (x_max, y_max))``
                [m].
            resolution_m: side of a cell [m].

        Returns:
            The grid.

        Raises:
            ValueError: the bounds are empty or not finite, or the resolution is not
                positive.
        """
        (x_min, y_min), (x_max, y_max) = bounds_xy_m
        lo = np.array([x_min, y_min], dtype=np.float64)
        hi = np.array([x_max, y_max], dtype=np.float64)
        if not (
            np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(lo < hi)
        ):
            raise ValueError(
                f"bounds_xy_m must be ((x_min, y_min), (x_max, y_max)) with "
                f"min < max, got {bounds_xy_m}"
            )
        if not (math.isfinite(resolution_m) and resolution_m > 0.0):
            raise ValueError(f"resolution_m must be positive, got {resolution_m}")
        n_cells = np.ceil((hi - lo) / resolution_m - 1e-9).astype(np.int64) + 2
        if int(np.prod(n_cells)) > _MAX_CELLS:
            raise ValueError(
                f"the room needs {int(np.prod(n_cells))} cells at {resolution_m} m, "
                f"more than {_MAX_CELLS}: use a coarser resolution"
            )
        origin = lo - resolution_m
        cx = origin[0] + (np.arange(n_cells[0]) + 0.5) * resolution_m
        cy = origin[1] + (np.arange(n_cells[1]) + 0.5) * resolution_m
        gx, gy = np.meshgrid(cx, cy, indexing="ij")
        # A cell reaching outside the bounds (by more than touching) is wall.
        reach = 0.5 * resolution_m - _TOUCH_M
        occupied = (
            (gx - reach < lo[0])
            | (gx + reach > hi[0])
            | (gy - reach < lo[1])
            | (gy + reach > hi[1])
        )
        for footprint in footprints:
            occupied |= _overlaps(footprint, gx, gy, resolution_m)
        return cls(origin_xy_m=origin, resolution_m=resolution_m, occupied=occupied)

    @property
    def shape(self) -> tuple[int, int]:
        """Cells along world x and along world y."""
        nx, ny = self.occupied.shape
        return int(nx), int(ny)

    def with_points(self, points_xy: ArrayLike) -> OccupancyGrid:
        """A copy with the cells holding some points marked occupied.

        Args:
            points_xy: points in the world frame, (n, 2) [m] (e.g. laser returns);
                further columns (z) are ignored; points outside the grid or not
                finite are ignored.

        Returns:
            The new grid (this one is unchanged).
        """
        points = np.asarray(points_xy, dtype=np.float64)
        if points.ndim != 2 or points.shape[1] < 2:
            raise ValueError(f"points_xy must be (n, 2), got shape {points.shape}")
        occupied = self.occupied.copy()
        xy = points[:, :2]
        xy = xy[np.all(np.isfinite(xy), axis=1)]
        cells = self._cells(xy)
        inside = self._inside(cells)
        occupied[cells[inside, 0], cells[inside, 1]] = True
        return OccupancyGrid(
            origin_xy_m=self.origin_xy_m,
            resolution_m=self.resolution_m,
            occupied=occupied,
        )

    def clearance_m(self) -> FloatArray:
        """Distance of every cell's centre to the nearest occupied cell's [m].

        Computed once (``scipy.ndimage.distance_transform_edt``) and cached; 0 on
        occupied cells, ``inf`` everywhere on a grid with no occupied cell.

        Returns:
            Read-only array of shape ``(nx, ny)``, indexed ``[ix, iy]``.
        """
        if self._clearance is None:
            if self.occupied.any():
                clearance = np.asarray(
                    distance_transform_edt(~self.occupied, sampling=self.resolution_m),
                    dtype=np.float64,
                )
            else:
                clearance = np.full(self.occupied.shape, np.inf)
            clearance.setflags(write=False)
            object.__setattr__(self, "_clearance", clearance)
        assert self._clearance is not None
        return self._clearance

    def cell_of(self, xy: ArrayLike) -> tuple[int, int]:
        """The cell holding a point (it may lie outside the grid: see ``contains``).

        Args:
            xy: a point in the world frame, (2,) [m].

        Returns:
            ``(ix, iy)``.
        """
        point = _point(xy, "xy")
        ix, iy = self._cells(point[None, :])[0]
        return int(ix), int(iy)

    def center_of(self, cell: tuple[int, int]) -> FloatArray:
        """A cell's centre in the world frame, (2,) [m]."""
        ix, iy = cell
        return self.origin_xy_m + (np.array([ix, iy], dtype=np.float64) + 0.5) * (
            self.resolution_m
        )

    def contains(self, cell: tuple[int, int]) -> bool:
        """Whether a cell index lies in the grid."""
        nx, ny = self.shape
        return 0 <= cell[0] < nx and 0 <= cell[1] < ny

    def clearance_at(self, points_xy: ArrayLike) -> FloatArray:
        """The clearance of the cells holding some points [m].

        Args:
            points_xy: points in the world frame, (n, 2) [m].

        Returns:
            (n,) clearances; 0 for points outside the grid or not finite.
        """
        points = np.asarray(points_xy, dtype=np.float64).reshape(-1, 2)
        result = np.zeros(len(points))
        finite = np.all(np.isfinite(points), axis=1)
        cells = self._cells(np.where(finite[:, None], points, 0.0))
        ok = finite & self._inside(cells)
        result[ok] = self.clearance_m()[cells[ok, 0], cells[ok, 1]]
        return result

    def is_free(self, xy: ArrayLike, radius_m: float = 0.0) -> bool:
        """Whether a disc of some radius fits at a point.

        Args:
            xy: the disc's centre in the world frame, (2,) [m].
            radius_m: the disc's radius [m].

        Returns:
            ``True`` when the cell holding the point is in the grid, not occupied
            and its clearance is at least ``radius_m``.
        """
        cell = self.cell_of(xy)
        if not self.contains(cell) or self.occupied[cell]:
            return False
        return bool(self.clearance_m()[cell] >= radius_m)

    def segment_clearance_m(self, start_xy: ArrayLike, end_xy: ArrayLike) -> float:
        """The least clearance of the cells a straight segment touches [m].

        Exact on the grid: every cell the closed segment passes through or touches
        (at a corner, too) counts, not samples along it.

        Args:
            start_xy: one end in the world frame, (2,) [m].
            end_xy: the other end, (2,) [m].

        Returns:
            The least clearance; 0 if the segment leaves the grid.
        """
        a = _point(start_xy, "start_xy")
        b = _point(end_xy, "end_xy")
        res = self.resolution_m
        # Grid coordinates: cell (i, j) is [i, i + 1) x [j, j + 1).
        ga = (a - self.origin_xy_m) / res
        gb = (b - self.origin_xy_m) / res
        d = gb - ga
        params = [np.array([0.0, 1.0])]
        for axis in range(2):
            if d[axis] != 0.0:
                lo, hi = sorted((ga[axis], gb[axis]))
                lines = np.arange(math.ceil(lo), math.floor(hi) + 1, dtype=np.float64)
                params.append((lines - ga[axis]) / d[axis])
        t = np.clip(np.concatenate(params), 0.0, 1.0)
        points = ga[None, :] + t[:, None] * d[None, :]
        # Each cell the segment enters is entered where it crosses a grid line:
        # the four cells around every crossing (and around both ends) cover them.
        nudges = _NUDGE * np.array([[1, 1], [1, -1], [-1, 1], [-1, -1]], dtype=float)
        around = (points[:, None, :] + nudges[None, :, :]).reshape(-1, 2)
        cells = np.floor(around).astype(np.int64)
        inside = self._inside(cells)
        if not inside.all():
            return 0.0
        return float(self.clearance_m()[cells[:, 0], cells[:, 1]].min())

    def _cells(self, points_xy: FloatArray) -> NDArray[np.int64]:
        """Cell indices (n, 2) of points (n, 2) [m], inside the grid or not."""
        scaled = (points_xy - self.origin_xy_m) / self.resolution_m
        # Clip before the cast so far-away points do not overflow.
        return np.floor(np.clip(scaled, -1.0, float(_MAX_CELLS))).astype(np.int64)

    def _inside(self, cells: NDArray[np.int64]) -> BoolArray:
        """Which cell indices (n, 2) lie in the grid."""
        nx, ny = self.shape
        return np.asarray(
            (cells[:, 0] >= 0)
            & (cells[:, 0] < nx)
            & (cells[:, 1] >= 0)
            & (cells[:, 1] < ny)
        )


def _point(xy: ArrayLike, what: str) -> FloatArray:
    """A finite point (2,) [m], or ValueError."""
    point = np.asarray(xy, dtype=np.float64).reshape(-1)
    if point.shape != (2,) or not np.all(np.isfinite(point)):
        raise ValueError(f"{what} must be 2 finite numbers, got {point}")
    return point


def _overlaps(
    footprint: Footprint, gx: FloatArray, gy: FloatArray, resolution_m: float
) -> BoolArray:
    """Which cells (centres ``gx``, ``gy``) a footprint overlaps, by separating axes.

    Two convex polygons are disjoint exactly when their projections on one of
    their edge normals are; for a rectangle and a square cell those are the world
    axes and the rectangle's own two axes. Touching along an edge is no overlap.
    """
    c, s = math.cos(footprint.yaw_rad), math.sin(footprint.yaw_rad)
    half_a, half_b = 0.5 * footprint.size_m[0], 0.5 * footprint.size_m[1]
    half_cell = 0.5 * resolution_m
    dx = gx - footprint.center_xy_m[0]
    dy = gy - footprint.center_xy_m[1]
    # The rectangle projected on the world axes.
    on_x = np.abs(dx) < abs(c) * half_a + abs(s) * half_b + half_cell
    on_y = np.abs(dy) < abs(s) * half_a + abs(c) * half_b + half_cell
    # The cell projected on the rectangle's axes.
    cell_half = half_cell * (abs(c) + abs(s))
    # Less than a nanometre of overlap is touching (edges on cell boundaries).
    half_cell -= _TOUCH_M
    cell_half -= _TOUCH_M
    along = np.abs(dx * c + dy * s) < half_a + cell_half
    across = np.abs(-dx * s + dy * c) < half_b + cell_half
    return np.asarray(on_x & on_y & along & across)
