"""The supporting plane: horizontal planes found by RANSAC, the highest large one.

The camera pose gives the direction of gravity, so only planes whose normal is
within ``max_tilt_deg`` of the world's up axis are candidates. Planes are found one
after another (the inliers of each removed before the next search); a candidate
needs at least ``min_fraction`` of the valid points, which keeps object tops out,
and the highest candidate is the surface objects stand on (a table above the floor).
Each is refined by a least-squares fit to its inliers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from common import SPEC_CONFIG

__all__ = ("Plane", "PlaneSearch", "find_support_plane", "ransac_plane")

_UP = np.array([0.0, 0.0, 1.0])
#: Inliers used by the least-squares refit (every k-th one): enough that the
#: normal's error is far below the inlier band's.
_FIT_POINTS = 5000


@dataclass(frozen=True, slots=True, kw_only=True)
class PlaneSearch:
    """RANSAC settings for the supporting plane.

    Attributes:
        iterations: hypotheses per plane.
        sample_size: points drawn from the cloud to score hypotheses (the refit
            uses every point).
        inlier_distance_m: largest point-to-plane distance of an inlier [m].
        max_tilt_deg: largest angle between a plane's normal and world up [deg].
        min_fraction: smallest share of the valid points a supporting plane holds.
        max_planes: how many planes are searched, highest taken [-].
        level_within_deg: a refitted plane tilted more than this [deg] has
            mixed two surfaces at different heights (a table top and a sofa's
            seat 4 cm lower behind it, seen at a grazing angle, fit one plane
            1.7 degrees off level): it is fitted again from the horizontal band
            at its inliers' most common height. Furniture is level; the Table 1
            tables fit within 0.1 degrees.
    """

    __pydantic_config__ = SPEC_CONFIG

    iterations: int = 120
    sample_size: int = 4000
    inlier_distance_m: float = 0.008
    max_tilt_deg: float = 10.0
    min_fraction: float = 0.05
    max_planes: int = 3
    level_within_deg: float = 1.0

    def __post_init__(self) -> None:
        if self.iterations < 1 or self.sample_size < 3 or self.max_planes < 1:
            raise ValueError("iterations, max_planes >= 1 and sample_size >= 3")
        if self.inlier_distance_m <= 0.0 or not 0.0 < self.min_fraction < 1.0:
            raise ValueError("inlier_distance_m > 0 and 0 < min_fraction < 1")
        if not 0.0 <= self.max_tilt_deg < 90.0:
            raise ValueError("max_tilt_deg must be in [0, 90)")
        if not 0.0 < self.level_within_deg < 90.0:
            raise ValueError("level_within_deg must be in (0, 90)")


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Plane:
    """A plane ``normal . p = offset_m`` with its normal pointing up.

    Attributes:
        normal_world: unit normal in the world, (3,), ``normal[2] > 0``.
        offset_m: distance of the plane from the world origin along the normal [m].
        n_inliers: points within the inlier distance of it.
        rms_m: root mean square distance of the inliers [m].
    """

    normal_world: NDArray[np.float64]
    offset_m: float
    n_inliers: int
    rms_m: float

    def __post_init__(self) -> None:
        self.normal_world.setflags(write=False)

    def height_at(self, xy: NDArray[np.float64]) -> float:
        """Height of the plane above the world's x-y point ``xy`` (2,) [m]."""
        n = self.normal_world
        return float((self.offset_m - n[0] * xy[0] - n[1] * xy[1]) / n[2])

    def signed_distance(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """Height of ``points`` (..., 3) above the plane along its normal [m]."""
        return np.asarray(points @ self.normal_world - self.offset_m)


def ransac_plane(
    points: NDArray[np.float64],
    rng: np.random.Generator,
    search: PlaneSearch,
) -> tuple[NDArray[np.float64], float] | None:
    """Best near-horizontal plane through ``points`` by RANSAC (Fischler, Bolles 1981).

    Args:
        points: candidate points, (n, 3) [m], finite.
        rng: draws the samples and hypotheses.
        search: settings.

    Returns:
        ``(normal (3,), offset)`` of the hypothesis with most inliers among the
        sample, normal up; ``None`` when fewer than 3 points or no hypothesis is
        horizontal enough.
    """
    n = points.shape[0]
    if n < 3:
        return None
    sample = points[rng.choice(n, size=min(n, search.sample_size), replace=False)]
    triples = sample[rng.integers(0, sample.shape[0], size=(search.iterations, 3))]
    normals = np.cross(triples[:, 1] - triples[:, 0], triples[:, 2] - triples[:, 0])
    norms = np.linalg.norm(normals, axis=1)
    ok = norms > 1e-12
    if not np.any(ok):
        return None
    normals = normals[ok] / norms[ok, None]
    normals *= np.sign(normals[:, 2:3] + 1e-300)  # point up
    anchors = triples[ok, 0]
    horizontal = normals[:, 2] >= math.cos(math.radians(search.max_tilt_deg))
    if not np.any(horizontal):
        return None
    normals, anchors = normals[horizontal], anchors[horizontal]
    offsets = np.einsum("ij,ij->i", normals, anchors)
    distances = np.abs(sample @ normals.T - offsets)  # (n_sample, n_hypotheses)
    counts = np.count_nonzero(distances <= search.inlier_distance_m, axis=0)
    best = int(np.argmax(counts))
    return normals[best], float(offsets[best])


def _refine(
    points: NDArray[np.float64], normal: NDArray[np.float64], offset: float, tol: float
) -> tuple[Plane, NDArray[np.bool_]]:
    """Least-squares refit (smallest principal axis) to the inliers, twice."""
    inliers = np.abs(points @ normal - offset) <= tol
    for _ in range(2):
        if np.count_nonzero(inliers) < 3:
            break
        members = points[inliers]
        # A regular subsample of the inliers is as good a fit and much cheaper.
        members = members[:: max(1, members.shape[0] // _FIT_POINTS)]
        centre = members.mean(axis=0)
        spread = members - centre
        # The normal is the eigenvector of the 3 x 3 scatter matrix with the
        # smallest eigenvalue (as the SVD of the points would give, 10x cheaper).
        _, vectors = np.linalg.eigh(spread.T @ spread)
        normal = vectors[:, 0] * (1.0 if vectors[2, 0] >= 0.0 else -1.0)
        offset = float(normal @ centre)
        inliers = np.abs(points @ normal - offset) <= tol
    residual = points[inliers] @ normal - offset
    rms = float(np.sqrt(np.mean(residual**2))) if residual.size else math.inf
    plane = Plane(
        normal_world=np.array(normal, dtype=np.float64),
        offset_m=offset,
        n_inliers=int(np.count_nonzero(inliers)),
        rms_m=rms,
    )
    return plane, inliers


#: Bin of the height histogram of :func:`_most_common_height` [m].
_HEIGHT_BIN_M = 0.004


def _most_common_height(z: NDArray[np.float64]) -> float:
    """The centre of the fullest 4 mm bin of heights [m]."""
    low = float(z.min())
    bins = np.floor((z - low) / _HEIGHT_BIN_M).astype(np.intp)
    return low + (float(np.argmax(np.bincount(bins))) + 0.5) * _HEIGHT_BIN_M


def find_support_plane(
    points: NDArray[np.float64],
    rng: np.random.Generator,
    search: PlaneSearch = PlaneSearch(),
) -> tuple[Plane, NDArray[np.bool_]] | None:
    """The highest large horizontal plane among ``points``.

    Args:
        points: valid world points, (n, 3) [m].
        rng: the RANSAC generator (the result depends only on it and the points).
        search: settings.

    Returns:
        ``(plane, inliers)`` with ``inliers`` a ``bool (n,)`` mask of ``points``,
        or ``None`` when no horizontal plane holds ``min_fraction`` of the points.
    """
    n = points.shape[0]
    remaining = np.ones(n, dtype=bool)
    found: list[tuple[Plane, NDArray[np.bool_]]] = []
    need = search.min_fraction * n
    for _ in range(search.max_planes):
        index = np.flatnonzero(remaining)
        if index.size < max(3.0, need):
            break
        hypothesis = ransac_plane(points[index], rng, search)
        if hypothesis is None:
            break
        plane, inliers = _refine(points, *hypothesis, search.inlier_distance_m)
        inliers &= remaining
        if float(plane.normal_world @ _UP) < math.cos(
            math.radians(search.level_within_deg)
        ) and np.any(inliers):
            plane, inliers = _refine(
                points,
                _UP,
                _most_common_height(points[inliers, 2]),
                search.inlier_distance_m,
            )
            inliers &= remaining
        if np.count_nonzero(inliers) < need:
            break
        up = float(plane.normal_world @ _UP)
        if up >= math.cos(math.radians(search.max_tilt_deg)):
            found.append((plane, inliers))
        remaining &= ~inliers
    if not found:
        return None
    # The highest plane: the one with the largest mean height of its inliers.
    return max(found, key=lambda pi: float(np.mean(points[pi[1], 2])))
