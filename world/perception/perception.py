"""``Perception``: the robot's eyes, from one head RGB-D frame to a detection.

It uses only what the robot's sensor gives (the image, the depth, the intrinsics
and the camera pose); ground truth is the referee's and never reaches it. Steps:
point cloud, supporting plane (RANSAC), objects on it, the target among them (the
only or largest one, or the one an :class:`AppearanceModel` names), and its
position: eq. (8), the mean of its points, or with ``correction="extent"`` the
centre of its fitted box.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from common import SPEC_CONFIG
from world.errors import UnknownNameError
from world.perception.appearance import AppearanceModel, appearance_features
from world.perception.cloud import point_cloud
from world.perception.clusters import ClusterSettings
from world.perception.detection import (
    CentroidCorrection,
    Detection,
    NotDetected,
    NotDetectedReason,
)
from world.perception.faults import PerceptionFaults
from world.perception.plane import PlaneSearch
from world.perception.segmentation import ObjectCandidate, Segmentation, segment_cloud
from world.robot.readings import RGBDFrame

__all__ = ("Perception", "PerceptionParams", "image_borders_touched")


def image_borders_touched(
    pixels_uv: NDArray[np.int32], shape: tuple[int, ...], stride: int
) -> tuple[str, ...]:
    """The image borders that pixels lie on (within one grid step).

    Args:
        pixels_uv: image columns and rows, ``(n, 2)`` [px].
        shape: the image's ``(rows, columns)`` [px].
        stride: the grid's pixel step [px].

    Returns:
        A subset of ``("top", "bottom", "left", "right")``, in that order.
    """
    if len(pixels_uv) == 0:
        return ()
    rows, cols = int(shape[0]), int(shape[1])
    u, v = pixels_uv[:, 0], pixels_uv[:, 1]
    touched = (
        ("top", int(v.min()) < stride),
        ("bottom", int(v.max()) >= rows - stride),
        ("left", int(u.min()) < stride),
        ("right", int(u.max()) >= cols - stride),
    )
    return tuple(side for side, hit in touched if hit)


@dataclass(frozen=True, slots=True, kw_only=True)
class PerceptionParams:
    """Perception settings (a skill's ``params:`` may carry them).

    Attributes:
        pixel_stride: use every n-th row and column of the image [px]; 2 keeps
            thousands of points on a small object at 1 m and quarters the cost.
        correction: ``"none"`` (eq. 8) or ``"extent"`` (box centre); see
            :data:`world.perception.CentroidCorrection`.
        plane: supporting-plane search.
        objects: how points above the plane become objects.
        max_match_cost: largest appearance cost at which a candidate may be the
            requested target [-] (module :mod:`.appearance`).
        min_valid_fraction: fewest depth returns, as a share of the grid, to
            search at all.
        max_logged_points: most points kept in a detection for logging.
    """

    __pydantic_config__ = SPEC_CONFIG
    pixel_stride: int = 2
    correction: CentroidCorrection = "none"
    plane: PlaneSearch = field(default_factory=PlaneSearch)
    objects: ClusterSettings = field(default_factory=ClusterSettings)
    max_match_cost: float = 6.0
    min_valid_fraction: float = 0.05
    max_logged_points: int = 5000

    def __post_init__(self) -> None:
        if self.pixel_stride < 1:
            raise ValueError("pixel_stride must be >= 1")
        if self.max_match_cost <= 0.0 or not 0.0 <= self.min_valid_fraction < 1.0:
            raise ValueError("max_match_cost > 0 and 0 <= min_valid_fraction < 1")
        if self.max_logged_points < 1:
            raise ValueError("max_logged_points must be >= 1")


class Perception:
    """Detects objects on a supporting surface in head RGB-D frames.

    Args:
        params: settings.
        appearance: known objects' appearances; needed to ask for a ``target``
            and to label detections.
        faults: injected faults applied to every detection (tests and fault
            campaigns; ``None``: none).
    """

    def __init__(
        self,
        params: PerceptionParams = PerceptionParams(),
        appearance: AppearanceModel | None = None,
        *,
        faults: PerceptionFaults | None = None,
    ) -> None:
        self._params = params
        self._appearance = appearance
        self._faults = faults or PerceptionFaults()

    @property
    def params(self) -> PerceptionParams:
        """The settings."""
        return self._params

    @property
    def appearance(self) -> AppearanceModel | None:
        """The appearance model, if any."""
        return self._appearance

    @property
    def faults(self) -> PerceptionFaults:
        """The injected faults (none by default)."""
        return self._faults

    def with_params(self, params: PerceptionParams) -> Perception:
        """The same perception (appearance model, faults) with other settings.

        Skills derive their own perception from the shared one with this, never
        by constructing one, so injected faults reach every detection.

        Args:
            params: the settings.

        Returns:
            A new perception.
        """
        return Perception(params, self._appearance, faults=self._faults)

    def with_faults(self, faults: PerceptionFaults) -> Perception:
        """The same perception with these faults injected.

        Args:
            faults: the faults.

        Returns:
            A new perception.
        """
        return Perception(self._params, self._appearance, faults=faults)

    def __repr__(self) -> str:
        known = None if self._appearance is None else len(self._appearance.objects)
        return (
            f"Perception(correction={self._params.correction!r}, "
            f"stride={self._params.pixel_stride}, known_objects={known})"
        )

    def segment(
        self, frame: RGBDFrame, *, rng: np.random.Generator
    ) -> Segmentation | NotDetected:
        """The supporting plane and every object on it (no target chosen).

        Args:
            frame: one head RGB-D frame.
            rng: the RANSAC generator.

        Returns:
            The segmentation, or :class:`NotDetected` (no depth, no surface).
        """
        p = self._params
        cloud = point_cloud(frame, stride=p.pixel_stride)
        if cloud.n_valid < max(3.0, p.min_valid_fraction * cloud.valid.size):
            return NotDetected(
                reason=NotDetectedReason.NO_DEPTH,
                message=f"only {cloud.n_valid} of {cloud.valid.size} pixels have depth",
                time_s=frame.time_s,
            )
        seg = segment_cloud(cloud, rng, plane_search=p.plane, clusters=p.objects)
        if seg is None:
            return NotDetected(
                reason=NotDetectedReason.NO_SUPPORT,
                message=(
                    "no horizontal plane holds "
                    f"{p.plane.min_fraction:.0%} of the points in view"
                ),
                time_s=frame.time_s,
            )
        return seg

    def detect(
        self,
        frame: RGBDFrame,
        *,
        target: str | None = None,
        rng: np.random.Generator,
        nearest_to_xy: tuple[float, float] | None = None,
    ) -> Detection | NotDetected:
        """Find the target on the supporting surface in view.

        Args:
            frame: one head RGB-D frame.
            target: an object id of the appearance model, or ``None`` for any
                object on the surface: the largest (the Table 1 campaigns have
                one), or with ``nearest_to_xy`` the nearest.
            nearest_to_xy: without a ``target``, take the object whose centroid
                is nearest this world point (the robot's base: "any object on
                this surface, nearest first") [m].
            rng: the RANSAC generator; the same frame and seed give the same
                result.

        Returns:
            The detection, or :class:`NotDetected` with the reason. Not finding
            the object never raises.

        Raises:
            UnknownNameError: ``target`` is given but the appearance model (or the
                lack of one) does not know it: a setup error.
        """
        if target is not None:
            if self._appearance is None:
                raise UnknownNameError(
                    "object",
                    target,
                    (),
                    fix="Give Perception an AppearanceModel to ask for a target",
                )
            self._appearance.require(target)
        seg = self.segment(frame, rng=rng)
        if isinstance(seg, NotDetected):
            return NotDetected(
                reason=seg.reason,
                message=seg.message,
                time_s=seg.time_s,
                target=target,
            )
        table_z = seg.plane.offset_m / float(seg.plane.normal_world[2])
        if not seg.candidates:
            return NotDetected(
                reason=NotDetectedReason.NO_OBJECT,
                message=f"nothing stands on the surface at {table_z:.3f} m",
                time_s=frame.time_s,
                target=target,
                table_height_m=table_z,
            )
        candidates = seg.candidates
        if target is None and nearest_to_xy is not None:
            here = np.asarray(nearest_to_xy, dtype=float)
            candidates = tuple(
                sorted(
                    candidates,
                    key=lambda c: float(np.hypot(*(c.centroid_world[:2] - here))),
                )
            )
        chosen, label, cost = self._choose(candidates, target, frame.depth_m.shape)
        if chosen is None:
            return NotDetected(
                reason=NotDetectedReason.TARGET_NOT_FOUND,
                message=(
                    f"none of {len(seg.candidates)} object(s) on the surface is "
                    f"identified as {target!r} (its lowest cost {cost:.2f}; a match "
                    f"needs the lowest cost of all objects and at most "
                    f"{self._params.max_match_cost})"
                ),
                time_s=frame.time_s,
                target=target,
                n_candidates=len(seg.candidates),
                table_height_m=table_z,
            )
        return self._faults.apply(self._detection(frame, seg, chosen, label, cost))

    def _choose(
        self,
        candidates: tuple[ObjectCandidate, ...],
        target: str | None,
        image_shape: tuple[int, ...],
    ) -> tuple[ObjectCandidate | None, str | None, float]:
        """The candidate to report, its label and its cost.

        A candidate cut off by the image's border is identified by extents that
        are lower bounds (``AppearanceFeatures.partial``); once found, ``detect``
        looks at it again centred.
        """
        model = self._appearance
        if model is None:
            return candidates[0], None, 0.0
        stride = self._params.pixel_stride
        labelled = []
        for c in candidates:
            partial = bool(image_borders_touched(c.pixels_uv, image_shape, stride))
            features = appearance_features(c.rgb, c.box, partial=partial)
            label, cost = model.identify(features)
            labelled.append((c, label, cost, features))
        if target is None:
            c, label, cost, _ = labelled[0]
            return c, label, cost
        wanted = model.require(target)
        best: tuple[ObjectCandidate | None, float] = (None, float("inf"))
        for c, label, _, features in labelled:
            cost = wanted.cost(features)
            if label == target and cost < best[1]:
                best = (c, cost)
        if best[0] is None or best[1] > self._params.max_match_cost:
            return None, target, min(wanted.cost(f) for *_, f in labelled)
        return best[0], target, best[1]

    def _detection(
        self,
        frame: RGBDFrame,
        seg: Segmentation,
        c: ObjectCandidate,
        label: str | None,
        cost: float,
    ) -> Detection:
        p = self._params
        position = c.centroid_world if p.correction == "none" else c.box.center_world
        keep = np.linspace(0, c.n_points - 1, min(c.n_points, p.max_logged_points))
        keep = np.unique(keep.round().astype(np.intp))
        return Detection(
            time_s=frame.time_s,
            position_world=np.array(position, dtype=np.float64),
            centroid_world=np.array(c.centroid_world, dtype=np.float64),
            box=c.box,
            table_height_m=seg.plane.height_at(c.centroid_world[:2]),
            plane=seg.plane,
            correction=p.correction,
            n_points=c.n_points,
            label=label,
            score=float(np.exp(-cost)),
            n_candidates=len(seg.candidates),
            points_world=np.array(c.points_world[keep], dtype=np.float64),
            rgb=np.array(c.rgb[keep], dtype=np.uint8),
            cut_off=image_borders_touched(
                c.pixels_uv, frame.depth_m.shape, p.pixel_stride
            ),
            others=tuple(o.box for o in seg.candidates if o is not c),
        )
