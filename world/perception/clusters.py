"""Objects on the support: points above the plane, grouped by image connectivity.

A grid pixel belongs to an object when its point lies between ``min_height_m`` and
``max_height_m`` above the supporting plane and over the support's extent (the
convex hull of the plane's inliers, grown by ``support_margin_m``, rasterised on a
top-down grid). Pixels are grouped into connected components of the image grid
(8-connected, ``scipy.sparse.csgraph.connected_components``) in which two
neighbouring pixels are connected only if their depths differ by at most
``depth_jump_m``, so that objects overlapping in the image separate; components
closer than ``merge_distance_m`` in space are joined again (a cup's rim and its inner
wall, a mug's handle seen against its body), and components with fewer than
``min_points`` points are dropped.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from common import SPEC_CONFIG
from world.perception.cloud import PointCloud
from world.perception.plane import Plane

__all__ = ("ClusterSettings", "above_plane_mask", "cluster_objects")

#: Cell size of the top-down raster of the support's extent [m].
_SUPPORT_CELL_M = 0.005


@dataclass(frozen=True, slots=True, kw_only=True)
class ClusterSettings:
    """How points above the plane become objects.

    Attributes:
        min_height_m: lowest height above the plane of an object point [m]; below
            the thinnest object (the sponge, 0.014 m), above the plane's noise.
        max_height_m: highest [m].
        support_margin_m: how far beyond the support's visible extent an object
            point may lie [m].
        depth_jump_m: neighbouring pixels further apart than this in depth are not
            connected [m] (a surface seen at a grazing angle changes by ~1 cm per
            grid pixel at 1 m).
        merge_distance_m: components whose points come this close are one object
            [m]: the depth cut separates thin parts seen against their own body
            (a mug's handle, 2 cm away in the grid), and the sensor's holes at a
            rim open gaps of up to ~3 cm between a cup's body and its inner wall
            (3.5 cm joins every rim in ``python -m benchmarks perception``; 2.5 cm
            did before the depth model); objects standing closer than this are
            taken as one.
        fragment_fraction: a component with fewer points than this share of a
            larger one ...
        fragment_distance_m: ... and within this distance of it [m] is a part of
            it (the top of a tall box seen edge-on breaks into rows, a mug's handle
            may show only its far bar).
        min_points: fewest grid points of an object.
    """

    __pydantic_config__ = SPEC_CONFIG

    min_height_m: float = 0.006
    max_height_m: float = 0.45
    support_margin_m: float = 0.03
    depth_jump_m: float = 0.03
    merge_distance_m: float = 0.035
    fragment_fraction: float = 0.1
    fragment_distance_m: float = 0.06
    min_points: int = 25

    def __post_init__(self) -> None:
        if not 0.0 <= self.min_height_m < self.max_height_m:
            raise ValueError("need 0 <= min_height_m < max_height_m")
        if min(self.support_margin_m, self.depth_jump_m, self.merge_distance_m) < 0:
            raise ValueError("margins and distances must be >= 0")
        if not 0.0 <= self.fragment_fraction < 1.0 or self.fragment_distance_m < 0:
            raise ValueError("0 <= fragment_fraction < 1 and fragment_distance_m >= 0")
        if self.min_points < 1:
            raise ValueError("min_points must be >= 1")


def above_plane_mask(
    cloud: PointCloud,
    plane: Plane,
    support_inliers: NDArray[np.bool_],
    settings: ClusterSettings,
) -> NDArray[np.bool_]:
    """Grid pixels whose points stand on the support, ``bool (rows, cols)``.

    Args:
        cloud: the frame's grid of points.
        plane: the supporting plane.
        support_inliers: the plane's inlier pixels on the grid, ``bool (rows, cols)``.
        settings: thresholds.
    """
    pts = cloud.points_world
    with np.errstate(invalid="ignore"):
        height = plane.signed_distance(np.where(cloud.valid[..., None], pts, 0.0))
    mask = (
        cloud.valid
        & (height > settings.min_height_m)
        & (height < settings.max_height_m)
    )
    support_xy = pts[_main_support(support_inliers)][:, :2]
    if support_xy.shape[0] < 3 or not np.any(mask):
        return np.zeros_like(mask)
    return mask & _over_support(pts[..., :2], support_xy, settings.support_margin_m)


#: A patch of the plane's inliers counts as the support when it has at least this
#: share of the largest patch's pixels.
_SUPPORT_PATCH_FRACTION = 0.1


def _main_support(support_inliers: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """The plane's inlier pixels that belong to the surface itself.

    In a room, walls and the sides of furniture cross the plane's height: their
    pixels at that height are inliers too, in thin lines far from the surface,
    and with them in its hull a sofa's back would stand "on" the table. The
    surface is the largest 8-connected patch of inliers in the image and every
    patch at least :data:`_SUPPORT_PATCH_FRACTION` of its size (a top that an
    object in front cuts in two).
    """
    count, labels, stats, _ = cv2.connectedComponentsWithStats(
        support_inliers.astype(np.uint8), connectivity=8
    )
    if count <= 2:
        return support_inliers
    areas = stats[1:, cv2.CC_STAT_AREA]
    keep = np.flatnonzero(areas >= _SUPPORT_PATCH_FRACTION * areas.max()) + 1
    return np.isin(labels, keep)


def _over_support(
    xy: NDArray[np.float64], support_xy: NDArray[np.float64], margin_m: float
) -> NDArray[np.bool_]:
    """Whether each x-y point lies over the grown convex hull of ``support_xy``."""
    low = support_xy.min(axis=0) - margin_m - _SUPPORT_CELL_M
    cells = np.ceil((support_xy.max(axis=0) + margin_m - low) / _SUPPORT_CELL_M) + 2
    raster = np.zeros((int(cells[1]), int(cells[0])), dtype=np.uint8)
    hull = cv2.convexHull(((support_xy - low) / _SUPPORT_CELL_M).astype(np.int32))
    cv2.fillConvexPoly(raster, hull, 1)
    grow = max(1, round(margin_m / _SUPPORT_CELL_M))
    kernel = np.ones((2 * grow + 1, 2 * grow + 1), np.uint8)
    raster = np.asarray(cv2.dilate(raster, kernel), dtype=np.uint8)
    with np.errstate(invalid="ignore"):
        ij = np.floor((np.nan_to_num(xy, nan=-1e9) - low) / _SUPPORT_CELL_M)
    inside = (
        (ij[..., 0] >= 0)
        & (ij[..., 1] >= 0)
        & (ij[..., 0] < raster.shape[1])
        & (ij[..., 1] < raster.shape[0])
    )
    out = np.zeros(xy.shape[:-1], dtype=bool)
    rows = ij[..., 1][inside].astype(np.intp)
    cols = ij[..., 0][inside].astype(np.intp)
    out[inside] = raster[rows, cols] > 0
    return out


def cluster_objects(
    cloud: PointCloud, mask: NDArray[np.bool_], settings: ClusterSettings
) -> list[NDArray[np.intp]]:
    """Group the masked grid pixels into objects.

    Args:
        cloud: the frame's grid of points.
        mask: object pixels, ``bool (rows, cols)`` (:func:`above_plane_mask`).
        settings: thresholds.

    Returns:
        One array of flat grid indices (into ``rows * cols``) per object, the
        largest object first (ties by the smallest index, so the order is
        deterministic).
    """
    groups = _components(mask, cloud.depth_m, settings.depth_jump_m)
    # Specks (a few pixels along a silhouette) cannot make an object; leaving them
    # out before the pairwise merge keeps it cheap.
    groups = [g for g in groups if g.size >= max(3, settings.min_points // 5)]
    points = cloud.points_world.reshape(-1, 3)
    groups = _merge_close(groups, points, settings)
    groups = _absorb_fragments(groups, points, mask.shape, settings)
    groups = [g for g in groups if g.size >= settings.min_points]
    groups.sort(key=lambda g: (-g.size, int(g[0])))
    return groups


#: Neighbour offsets (row, column) of 8-connectivity, each pair once.
_NEIGHBOURS = ((0, 1), (1, 0), (1, 1), (1, -1))


def _components(
    mask: NDArray[np.bool_], depth: NDArray[np.float32], jump_m: float
) -> list[NDArray[np.intp]]:
    """Connected components of ``mask`` whose neighbours differ by <= ``jump_m``."""
    # scipy's graph and tree modules cost ~0.3 s to import: only when used.
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    rows, cols = mask.shape
    index = np.arange(rows * cols).reshape(rows, cols)
    d = depth.astype(np.float64)
    heads, tails = [], []
    for dr, dc in _NEIGHBOURS:
        c0, c1 = max(0, -dc), cols - max(0, dc)
        a = (slice(0, rows - dr), slice(c0, c1))
        b = (slice(dr, rows), slice(c0 + dc, c1 + dc))
        linked = mask[a] & mask[b] & (np.abs(d[a] - d[b]) <= jump_m)
        heads.append(index[a][linked])
        tails.append(index[b][linked])
    head, tail = np.concatenate(heads), np.concatenate(tails)
    graph = coo_matrix(
        (np.ones(head.size, dtype=np.int8), (head, tail)), shape=(rows * cols,) * 2
    )
    _, labels = connected_components(graph, directed=False)
    members = np.flatnonzero(mask.ravel())
    if members.size == 0:
        return []
    order = np.argsort(labels[members], kind="stable")
    sorted_members = members[order]
    cuts = np.flatnonzero(np.diff(labels[members][order])) + 1
    return list(np.split(sorted_members, cuts))


def _merge_close(
    groups: list[NDArray[np.intp]],
    points: NDArray[np.float64],
    settings: ClusterSettings,
) -> list[NDArray[np.intp]]:
    """Join groups whose points come within ``merge_distance_m`` (union-find)."""
    # scipy's graph and tree modules cost ~0.3 s to import: only when used.
    from scipy.spatial import cKDTree

    if len(groups) < 2 or settings.merge_distance_m <= 0.0:
        return groups
    trees = [cKDTree(points[g]) for g in groups]
    parent = list(range(len(groups)))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i in range(len(groups)):
        for j in range(i + 1, len(groups)):
            if root(i) == root(j):
                continue
            d, _ = trees[j].query(points[groups[i]], k=1)
            if float(np.min(d)) <= settings.merge_distance_m:
                parent[root(j)] = root(i)
    merged: dict[int, list[NDArray[np.intp]]] = {}
    for i, g in enumerate(groups):
        merged.setdefault(root(i), []).append(g)
    return [np.sort(np.concatenate(parts)) for parts in merged.values()]


def _absorb_fragments(
    groups: list[NDArray[np.intp]],
    points: NDArray[np.float64],
    shape: tuple[int, int],
    settings: ClusterSettings,
) -> list[NDArray[np.intp]]:
    """Join each small component to a much larger one it touches, repeatedly.

    A component is a fragment of another when it has fewer than
    ``fragment_fraction`` of its points and either touches it in the image (a
    surface seen edge-on, whose pixels jump in depth) or comes within
    ``fragment_distance_m`` of it in space; the grown component may then take
    further fragments.
    """
    # scipy's graph and tree modules cost ~0.3 s to import: only when used.
    from scipy.spatial import cKDTree

    if len(groups) < 2 or settings.fragment_fraction <= 0.0:
        return groups
    groups = sorted(groups, key=lambda g: (-g.size, int(g[0])))
    i = 0
    while i < len(groups):
        tree = cKDTree(points[groups[i]])
        near = _grown(groups[i], shape)
        j = i + 1
        while j < len(groups):
            small = groups[j]
            if small.size < settings.fragment_fraction * groups[i].size:
                touches = bool(np.any(near[small]))
                if not touches:
                    d, _ = tree.query(points[small], k=1)
                    touches = float(np.min(d)) <= settings.fragment_distance_m
                if touches:
                    groups[i] = np.sort(np.concatenate([groups[i], small]))
                    del groups[j]
                    tree = cKDTree(points[groups[i]])
                    near = _grown(groups[i], shape)
                    j = i + 1  # the grown component may reach fragments passed over
                    continue
            j += 1
        i += 1
    return groups


def _grown(group: NDArray[np.intp], shape: tuple[int, int]) -> NDArray[np.bool_]:
    """Flat mask of a group's pixels and their 8-neighbours on the grid."""
    mask = np.zeros(shape, dtype=np.uint8)
    mask.ravel()[group] = 1
    grown = cv2.dilate(mask, np.ones((3, 3), np.uint8))
    return np.asarray(grown.ravel() > 0)
