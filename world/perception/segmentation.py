"""One frame into a supporting plane and the objects standing on it.

This is the geometric half of perception: a point cloud (:mod:`.cloud`), the
supporting plane by RANSAC (:mod:`.plane`), the points above it grouped into objects
(:mod:`.clusters`), and for each object its eq. (8) centroid and its standing box
(:mod:`.box`). Which object is the target is decided afterwards
(:class:`world.perception.Perception`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from world.perception.box import OrientedBox, fit_oriented_box
from world.perception.cloud import PointCloud
from world.perception.clusters import ClusterSettings, above_plane_mask, cluster_objects
from world.perception.plane import Plane, PlaneSearch, find_support_plane

__all__ = ("ObjectCandidate", "Segmentation", "segment_cloud")


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class ObjectCandidate:
    """One object standing on the support, as seen.

    Attributes:
        points_world: its visible points, (n, 3) [m].
        rgb: their colours, ``uint8 (n, 3)``.
        pixels_uv: their image columns and rows, ``int32 (n, 2)`` [px].
        centroid_world: eq. (8), the mean of ``points_world``, (3,) [m].
        box: the standing box fitted to the points.
    """

    points_world: NDArray[np.float64]
    rgb: NDArray[np.uint8]
    pixels_uv: NDArray[np.int32]
    centroid_world: NDArray[np.float64]
    box: OrientedBox

    def __post_init__(self) -> None:
        for name in ("points_world", "rgb", "pixels_uv", "centroid_world"):
            getattr(self, name).setflags(write=False)

    @property
    def n_points(self) -> int:
        """Number of visible points."""
        return int(self.points_world.shape[0])


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Segmentation:
    """The supporting plane of a frame and the objects on it.

    Attributes:
        plane: the supporting plane.
        support_mask: grid pixels on the plane, ``bool (rows, cols)``.
        object_mask: grid pixels above it and over it, ``bool (rows, cols)``.
        candidates: the objects, largest first.
    """

    plane: Plane
    support_mask: NDArray[np.bool_]
    object_mask: NDArray[np.bool_]
    candidates: tuple[ObjectCandidate, ...]


def segment_cloud(
    cloud: PointCloud,
    rng: np.random.Generator,
    *,
    plane_search: PlaneSearch | None = None,
    clusters: ClusterSettings | None = None,
) -> Segmentation | None:
    r"""Find the supporting plane and the objects standing on it.

    The centroid of each object is eq. (8) of the paper,
    :math:`(x, y, z) = \frac{1}{o} \sum_k O_k`, over its ``o`` visible points.

    Args:
        cloud: the frame's grid of world points.
        rng: the RANSAC generator.
        plane_search: plane settings (default :class:`PlaneSearch`).
        clusters: object settings (default :class:`ClusterSettings`).

    Returns:
        The segmentation (possibly with no candidates), or ``None`` when there is no
        supporting plane in view.
    """
    plane_search = plane_search or PlaneSearch()
    clusters = clusters or ClusterSettings()
    valid_index = np.flatnonzero(cloud.valid.ravel())
    points = cloud.points_world.reshape(-1, 3)
    found = find_support_plane(points[valid_index], rng, plane_search)
    if found is None:
        return None
    plane, inliers = found
    support = np.zeros(cloud.valid.size, dtype=bool)
    support[valid_index[inliers]] = True
    support_mask = support.reshape(cloud.valid.shape)
    mask = above_plane_mask(cloud, plane, support_mask, clusters)
    rgb = cloud.rgb.reshape(-1, 3)
    uv = cloud.pixels_uv.reshape(-1, 2)
    candidates = []
    for group in cluster_objects(cloud, mask, clusters):
        pts = points[group]
        candidates.append(
            ObjectCandidate(
                points_world=pts,
                rgb=rgb[group],
                pixels_uv=uv[group],
                centroid_world=pts.mean(axis=0),
                box=fit_oriented_box(pts, plane),
            )
        )
    return Segmentation(
        plane=plane,
        support_mask=support_mask,
        object_mask=mask,
        candidates=tuple(candidates),
    )
