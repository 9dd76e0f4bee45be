"""Objects on the support: points above the plane, grouped by image connectivity.

A grid pixel belongs to an object when its point lies between ``min_height_m`` and
``max_height_m`` above the supporting plane and over the support's extent (the
convex hull of the plane's inliers, grown by ``support_margin_m``, rasterised on a
top-down grid). Pixels are grouped into connected components of the image
(``cv2.connectedComponentsWithStats``, 8-connected), after removing pixels at depth
jumps so that objects that overlap in the image separate; components closer than
``merge_distance_m`` in space are joined again (a cup's rim and its inner wall), and
components with fewer than ``min_points`` points are dropped.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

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
            connected [m].
        merge_distance_m: components whose points come this close are one object
            [m]: the depth cut separates thin parts seen against their own body
            (a mug's handle, 2 cm away in the grid); objects standing closer than
            this are taken as one.
        min_points: fewest grid points of an object.
    """

    __pydantic_config__ = SPEC_CONFIG

    min_height_m: float = 0.006
    max_height_m: float = 0.45
    support_margin_m: float = 0.03
    depth_jump_m: float = 0.03
    merge_distance_m: float = 0.025
    min_points: int = 25

    def __post_init__(self) -> None:
        if not 0.0 <= self.min_height_m < self.max_height_m:
            raise ValueError("need 0 <= min_height_m < max_height_m")
        if min(self.support_margin_m, self.depth_jump_m, self.merge_distance_m) < 0:
            raise ValueError("margins and distances must be >= 0")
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
    support_xy = pts[support_inliers][:, :2]
    if support_xy.shape[0] < 3 or not np.any(mask):
        return np.zeros_like(mask)
    return mask & _over_support(pts[..., :2], support_xy, settings.support_margin_m)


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
    keep = mask & ~_depth_edges(cloud.depth_m, settings.depth_jump_m)
    count, labels = cv2.connectedComponents(keep.astype(np.uint8), connectivity=8)
    flat = labels.ravel()
    groups = [np.flatnonzero(flat == k) for k in range(1, count)]
    groups = [g for g in groups if g.size > 0]
    groups = _merge_close(groups, cloud.points_world.reshape(-1, 3), settings)
    groups = [g for g in groups if g.size >= settings.min_points]
    groups.sort(key=lambda g: (-g.size, int(g[0])))
    return groups


def _depth_edges(depth: NDArray[np.float32], jump_m: float) -> NDArray[np.bool_]:
    """Far sides of depth jumps above ``jump_m`` between 4-neighbours."""
    d = depth.astype(np.float64)
    edge = np.zeros(d.shape, dtype=bool)
    dx = np.abs(np.diff(d, axis=1)) > jump_m
    dy = np.abs(np.diff(d, axis=0)) > jump_m
    # Cut on the far side of each jump: the near object keeps its silhouette,
    # what lies behind it loses a one-pixel border.
    near_left = d[:, :-1] < d[:, 1:]
    edge[:, 1:] |= dx & near_left
    edge[:, :-1] |= dx & ~near_left
    near_up = d[:-1, :] < d[1:, :]
    edge[1:, :] |= dy & near_up
    edge[:-1, :] |= dy & ~near_up
    return edge


def _merge_close(
    groups: list[NDArray[np.intp]],
    points: NDArray[np.float64],
    settings: ClusterSettings,
) -> list[NDArray[np.intp]]:
    """Join groups whose points come within ``merge_distance_m`` (union-find)."""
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
