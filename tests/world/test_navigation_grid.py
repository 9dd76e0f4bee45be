"""The occupancy grid: rasterised footprints, walls, points and clearance."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.typing import NDArray

from world.navigation import Footprint, OccupancyGrid

RES = 0.05
ROOM = ((0.0, 0.0), (5.0, 6.0))


def _centres(grid: OccupancyGrid) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    nx, ny = grid.shape
    cx = grid.origin_xy_m[0] + (np.arange(nx) + 0.5) * grid.resolution_m
    cy = grid.origin_xy_m[1] + (np.arange(ny) + 0.5) * grid.resolution_m
    gx, gy = np.meshgrid(cx, cy, indexing="ij")
    return gx, gy


def _distance_to_rectangle(
    gx: NDArray[np.float64], gy: NDArray[np.float64], fp: Footprint
) -> NDArray[np.float64]:
    """Exact distance of points to a filled oriented rectangle (0 inside)."""
    c, s = math.cos(fp.yaw_rad), math.sin(fp.yaw_rad)
    dx, dy = gx - fp.center_xy_m[0], gy - fp.center_xy_m[1]
    along = np.abs(dx * c + dy * s) - 0.5 * fp.size_m[0]
    across = np.abs(-dx * s + dy * c) - 0.5 * fp.size_m[1]
    return np.asarray(np.hypot(np.maximum(along, 0.0), np.maximum(across, 0.0)))


def test_empty_room_has_walls_around_free_floor() -> None:
    grid = OccupancyGrid.from_footprints([], ROOM, RES)
    assert grid.shape == (102, 122)
    np.testing.assert_allclose(grid.origin_xy_m, [-RES, -RES])
    gx, gy = _centres(grid)
    inside = (gx > 0.0) & (gx < 5.0) & (gy > 0.0) & (gy < 6.0)
    np.testing.assert_array_equal(grid.occupied, ~inside)
    assert grid.occupied[0, :].all() and grid.occupied[-1, :].all()
    assert grid.occupied[:, 0].all() and grid.occupied[:, -1].all()
    # Bounds off the cell boundaries: a cell reaching past them is wall.
    odd = OccupancyGrid.from_footprints([], ((0.0, 0.0), (1.02, 0.5)), RES)
    assert odd.shape == (23, 12)
    assert odd.occupied[21, 5] and not odd.occupied[20, 5]
    # (2.5, 1.0) lies in the cell centred at y = 1.025; the wall ring's centres are
    # at y = -0.025: 1.05 m apart.
    assert grid.clearance_at([[2.5, 1.0]])[0] == pytest.approx(1.05, abs=1e-9)
    # The room's centre is 2.5 m from the side walls (cell centre to wall centre).
    assert grid.clearance_at([[2.5, 3.0]])[0] == pytest.approx(2.55, abs=RES)


def test_rotated_rectangle_is_rasterised_conservatively() -> None:
    table = Footprint(
        center_xy_m=(2.5, 3.0), size_m=(1.0, 0.4), yaw_rad=math.pi / 4, name="table"
    )
    grid = OccupancyGrid.from_footprints([table], ROOM, RES)
    gx, gy = _centres(grid)
    distance = _distance_to_rectangle(gx, gy, table)
    walls = OccupancyGrid.from_footprints([], ROOM, RES).occupied
    on_table = grid.occupied & ~walls
    # Every cell whose centre is on the table is occupied ...
    assert on_table[distance == 0.0].all()
    # ... and no cell that cannot touch the table (its centre farther than half
    # a cell's diagonal) is.
    assert not on_table[distance > RES / math.sqrt(2.0) + 1e-9].any()
    # The cells a convex shape overlaps cover, on average over its position, the
    # area of the shape grown by a cell: A + r * (width_x + width_y) + r^2 =
    # 0.4 + 0.05 * 2 * 1.4 / sqrt(2) + 0.0025 m^2 = 200.5 cells.
    n = int(np.count_nonzero(on_table))
    assert 190 <= n <= 211
    # The yaw matters: 0.45 m along the table's own x is on it, 0.45 m along
    # world x is not.
    along = (2.5 + 0.45 * math.cos(math.pi / 4), 3.0 + 0.45 * math.sin(math.pi / 4))
    assert grid.occupied[grid.cell_of(along)]
    assert not grid.occupied[grid.cell_of((2.95, 3.0))]


def test_axis_aligned_rectangle_fills_exactly_its_cells() -> None:
    # Edges on cell boundaries: exactly the 24 x 16 cells under the table.
    table = Footprint(center_xy_m=(2.5, 3.0), size_m=(1.2, 0.8))
    grid = OccupancyGrid.from_footprints([table], ROOM, RES)
    walls = OccupancyGrid.from_footprints([], ROOM, RES).occupied
    assert int(np.count_nonzero(grid.occupied & ~walls)) == 24 * 16
    assert grid.occupied[grid.cell_of((1.91, 2.61))]
    assert not grid.occupied[grid.cell_of((1.89, 2.61))]


def test_with_points_marks_their_cells_only() -> None:
    grid = OccupancyGrid.from_footprints([], ROOM, RES)
    points = np.array(
        [
            [1.0, 1.0, 0.3],  # a laser return, z ignored
            [1.01, 1.02, 0.1],  # the same cell
            [3.33, 4.44, 0.0],
            [50.0, 50.0, 0.0],  # outside the grid: ignored
            [np.nan, 2.0, 0.0],  # invalid: ignored
        ]
    )
    seen = grid.with_points(points)
    added = seen.occupied & ~grid.occupied
    assert int(np.count_nonzero(added)) == 2
    assert added[grid.cell_of((1.0, 1.0))] and added[grid.cell_of((3.33, 4.44))]
    # The original is unchanged, and the new clearance drops near the points.
    assert not grid.occupied[grid.cell_of((1.0, 1.0))]
    assert grid.clearance_at([[1.2, 1.0]])[0] > 0.9
    assert seen.clearance_at([[1.2, 1.0]])[0] == pytest.approx(0.2, abs=1e-9)
    assert seen.is_free((1.3, 1.0), 0.25) and not seen.is_free((1.2, 1.0), 0.25)


def test_cells_centres_and_is_free() -> None:
    grid = OccupancyGrid.from_footprints([], ROOM, RES)
    cell = grid.cell_of((1.23, 4.56))
    assert cell == (25, 92)
    np.testing.assert_allclose(grid.center_of(cell), [1.225, 4.575])
    assert grid.cell_of(grid.center_of((7, 9))) == (7, 9)
    assert grid.contains(cell) and not grid.contains((-1, 3))
    assert not grid.contains(grid.cell_of((-1.0, 3.0)))
    assert grid.is_free((1.0, 1.0), 0.9) and not grid.is_free((1.0, 1.0), 1.1)
    assert not grid.is_free((-1.0, 3.0), 0.0)  # outside the map
    assert not grid.is_free((-0.01, 3.0), 0.0)  # in the wall ring


def test_clearance_is_cached_and_read_only() -> None:
    grid = OccupancyGrid.from_footprints([], ROOM, RES)
    first = grid.clearance_m()
    assert grid.clearance_m() is first
    assert first.shape == grid.shape
    assert float(first[grid.occupied].max()) == 0.0
    with pytest.raises(ValueError):
        first[3, 3] = 1.0
    with pytest.raises(ValueError):
        grid.occupied[3, 3] = True
    nothing = OccupancyGrid(
        origin_xy_m=np.zeros(2), resolution_m=0.1, occupied=np.zeros((4, 5), bool)
    )
    assert np.isinf(nothing.clearance_m()).all()


def test_segment_clearance_counts_every_cell_touched() -> None:
    occupied = np.zeros((40, 40), dtype=bool)
    occupied[11, 10] = True
    grid = OccupancyGrid(origin_xy_m=np.zeros(2), resolution_m=0.1, occupied=occupied)
    # The diagonal from the centre of (10, 10) to that of (20, 20) passes through
    # the corner point (1.1, 1.1), which the occupied cell (11, 10) touches.
    assert grid.segment_clearance_m((1.05, 1.05), (2.05, 2.05)) == 0.0
    # Shifted by a tenth of a cell it misses (11, 10) (passing through (10, 11)
    # instead): the least clearance is that of the start cell, beside it.
    assert grid.segment_clearance_m((1.04, 1.06), (2.04, 2.06)) == pytest.approx(0.1)
    # Through the occupied cell's middle.
    assert grid.segment_clearance_m((1.0, 0.5), (1.2, 1.5)) == 0.0
    # A segment far away: its least clearance is exactly that of the densely
    # sampled points along it (no cell is missed, none added).
    a, b = np.array([2.03, 0.21]), np.array([3.77, 3.41])
    t = np.linspace(0.0, 1.0, 20_001)[:, None]
    sampled = float(grid.clearance_at(a + t * (b - a)).min())
    assert grid.segment_clearance_m(a, b) == pytest.approx(sampled)
    # Leaving the grid counts as touching an obstacle.
    assert grid.segment_clearance_m((2.0, 2.0), (2.0, 5.0)) == 0.0


def test_invalid_inputs_are_refused() -> None:
    with pytest.raises(ValueError, match="size_m"):
        Footprint(center_xy_m=(0.0, 0.0), size_m=(1.0, 0.0))
    with pytest.raises(ValueError, match="center_xy_m"):
        Footprint(center_xy_m=(math.nan, 0.0), size_m=(1.0, 1.0))
    with pytest.raises(ValueError, match="bounds_xy_m"):
        OccupancyGrid.from_footprints([], ((0.0, 0.0), (0.0, 1.0)), RES)
    with pytest.raises(ValueError, match="resolution_m"):
        OccupancyGrid.from_footprints([], ROOM, 0.0)
    with pytest.raises(ValueError, match="cells"):
        OccupancyGrid.from_footprints([], ((0.0, 0.0), (1000.0, 1000.0)), RES)
    with pytest.raises(ValueError, match="points_xy"):
        OccupancyGrid.from_footprints([], ROOM, RES).with_points([1.0, 2.0])
