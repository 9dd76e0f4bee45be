r"""Telling objects apart by appearance and size, learned from rendered views.

An object's appearance is a colour histogram of its visible pixels (hue,
saturation, value; the value bins are coarse so that shading matters little) and
the extents of its standing box (longer footprint side, shorter side, height).
:func:`learn_appearance` averages them over views in which the object stands
alone (rendered by :func:`world.perception.render_training_views`), and keeps the
spread of the extents. A candidate's cost against an object is

.. math::

    c = \frac{d_B(h, \bar h)}{s_h} + \sqrt{\frac{1}{3} \sum_j
        \left(\frac{e_j - \bar e_j}{\max(\sigma_j, \sigma_{min})}\right)^2}

with :math:`d_B` the Bhattacharyya distance of the histograms (0 same, 1 disjoint)
and :math:`e` the extents; the lowest cost names the candidate.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
from numpy.typing import NDArray
from ruamel.yaml import YAML

from common import SPEC_CONFIG, load_yaml, parse_spec
from world.errors import UnknownNameError, WorldConfigError
from world.perception.box import OrientedBox

__all__ = (
    "HISTOGRAM_BINS",
    "AppearanceFeatures",
    "AppearanceModel",
    "ObjectAppearance",
    "appearance_features",
    "learn_appearance",
)

#: Histogram bins (hue, saturation, value).
HISTOGRAM_BINS: tuple[int, int, int] = (16, 4, 3)
#: File format version of a saved model.
SCHEMA_VERSION = 1
#: Bhattacharyya distance counted as one unit of cost: views of one object
#: differ by less than 0.15 under the scenes' lights, different colours by > 0.5.
COLOUR_SCALE = 0.15
#: Floor of an extent's spread [m]: the box fit is not better than ~3 grid pixels.
MIN_EXTENT_STD_M = 0.006


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class AppearanceFeatures:
    """Appearance of one seen object.

    Attributes:
        histogram: normalised HSV histogram (sums to 1), shape
            ``(prod(HISTOGRAM_BINS),)``.
        extents_m: (longer footprint side, shorter side, height) [m], (3,).
        partial: the object is cut off by the image's border, so each extent
            is only a lower bound (a tall can seen from 0.7 m with its top out
            of view is 0.21 of its 0.25 m high).
    """

    histogram: NDArray[np.float32]
    extents_m: NDArray[np.float64]
    partial: bool = False

    def __post_init__(self) -> None:
        self.histogram.setflags(write=False)
        self.extents_m.setflags(write=False)


def appearance_features(
    rgb: NDArray[np.uint8], box: OrientedBox, *, partial: bool = False
) -> AppearanceFeatures:
    """Colour histogram of an object's pixels and its box extents.

    Args:
        rgb: the object's pixel colours, ``uint8 (n, 3)``, n >= 1.
        box: its standing box.
        partial: the object is cut off by the image's border (its extents are
            lower bounds).

    Returns:
        The features.
    """
    hsv = cv2.cvtColor(np.ascontiguousarray(rgb.reshape(-1, 1, 3)), cv2.COLOR_RGB2HSV)
    hist = cv2.calcHist(
        [hsv], [0, 1, 2], None, list(HISTOGRAM_BINS), [0, 180, 0, 256, 0, 256]
    ).ravel()
    normalised = np.asarray(hist / max(float(hist.sum()), 1.0), dtype=np.float32)
    return AppearanceFeatures(
        histogram=normalised, extents_m=box.extents_sorted_m, partial=partial
    )


@dataclass(frozen=True, slots=True, kw_only=True)
class ObjectAppearance:
    """What one object looks like, averaged over its training views.

    Attributes:
        object_id: the object's name (``configs/objects/<name>.yaml``).
        n_views: training views.
        histogram: mean normalised HSV histogram.
        extents_mean_m: mean extents [m].
        extents_std_m: their standard deviation over the views [m].
    """

    __pydantic_config__ = SPEC_CONFIG
    object_id: str
    n_views: int
    histogram: tuple[float, ...]
    extents_mean_m: tuple[float, float, float]
    extents_std_m: tuple[float, float, float]

    def cost(self, features: AppearanceFeatures) -> float:
        """Dissimilarity of ``features`` to this object (module docstring) [-]."""
        ours = np.asarray(self.histogram, dtype=np.float32)
        colour = float(
            cv2.compareHist(ours, features.histogram, cv2.HISTCMP_BHATTACHARYYA)
        )
        std = np.maximum(np.asarray(self.extents_std_m), MIN_EXTENT_STD_M)
        z = (features.extents_m - np.asarray(self.extents_mean_m)) / std
        if features.partial:
            # Seen in part, an object may be larger than it looks, not smaller.
            z = np.maximum(z, 0.0)
        return colour / COLOUR_SCALE + math.sqrt(float(np.mean(z**2)))


@dataclass(frozen=True, slots=True, kw_only=True)
class AppearanceModel:
    """Appearances of known objects; names seen objects.

    Attributes:
        objects: one entry per object id.
        histogram_bins: the bins the histograms were made with.
        schema_version: file format version.
        note: how the model was learned.
    """

    __pydantic_config__ = SPEC_CONFIG
    objects: tuple[ObjectAppearance, ...]
    histogram_bins: tuple[int, int, int] = HISTOGRAM_BINS
    schema_version: int = SCHEMA_VERSION
    note: str = ""

    def __post_init__(self) -> None:
        if self.schema_version != SCHEMA_VERSION:
            raise ValueError(f"schema_version must be {SCHEMA_VERSION}")
        if tuple(self.histogram_bins) != HISTOGRAM_BINS:
            raise ValueError(f"histogram_bins must be {list(HISTOGRAM_BINS)}")
        size = math.prod(HISTOGRAM_BINS)
        for o in self.objects:
            if len(o.histogram) != size:
                raise ValueError(f"{o.object_id}: histogram needs {size} values")
        if len({o.object_id for o in self.objects}) != len(self.objects):
            raise ValueError("object ids must be unique")

    @property
    def _by_id(self) -> Mapping[str, ObjectAppearance]:
        return {o.object_id: o for o in self.objects}

    @property
    def object_ids(self) -> tuple[str, ...]:
        """The known object ids, sorted."""
        return tuple(sorted(self._by_id))

    def require(self, object_id: str) -> ObjectAppearance:
        """The appearance of ``object_id``.

        Raises:
            UnknownNameError: the model does not know the object.
        """
        try:
            return self._by_id[object_id]
        except KeyError:
            raise UnknownNameError(
                "object",
                object_id,
                self._by_id,
                fix="Learn the model with this object (learn_appearance)",
            ) from None

    def costs(self, features: AppearanceFeatures) -> dict[str, float]:
        """Cost of ``features`` against every known object, by id."""
        return {i: o.cost(features) for i, o in self._by_id.items()}

    def identify(self, features: AppearanceFeatures) -> tuple[str, float]:
        """The best-matching object id and its cost (ties: the smaller id)."""
        costs = self.costs(features)
        best = min(sorted(costs), key=lambda i: costs[i])
        return best, costs[best]

    def save(self, path: str | Path) -> Path:
        """Write the model as YAML (read it back with :meth:`load`)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        doc = {
            "schema_version": self.schema_version,
            "note": self.note,
            "histogram_bins": list(self.histogram_bins),
            "objects": [
                {
                    "object_id": o.object_id,
                    "n_views": o.n_views,
                    "extents_mean_m": [round(v, 6) for v in o.extents_mean_m],
                    "extents_std_m": [round(v, 6) for v in o.extents_std_m],
                    "histogram": [round(v, 6) for v in o.histogram],
                }
                for o in self.objects
            ],
        }
        yaml = YAML()
        yaml.default_flow_style = None
        yaml.width = 100
        with path.open("w", encoding="utf-8") as stream:
            stream.write(
                "# Lucy appearance model (world/perception/appearance.py): colour\n"
                "# histograms and box extents learned from rendered views.\n"
            )
            yaml.dump(doc, stream)
        return path

    @classmethod
    def load(cls, path: str | Path) -> AppearanceModel:
        """Read a model written by :meth:`save`.

        Raises:
            common.ConfigError: the file is missing or malformed (file and line).
        """
        data = load_yaml(path, what="appearance model")
        try:
            return parse_spec(cls, data, source=path, what="appearance model")
        except ValueError as exc:  # pragma: no cover - parse_spec wraps these
            raise WorldConfigError(str(exc), source=path) from exc


def learn_appearance(
    views: Iterable[tuple[str, AppearanceFeatures]], *, note: str = ""
) -> AppearanceModel:
    """Average the features of labelled views into a model.

    Args:
        views: ``(object_id, features)`` of views in which the object stood alone.
        note: stored in the model.

    Returns:
        The model, objects sorted by id.

    Raises:
        ValueError: no views.
    """
    grouped: dict[str, list[AppearanceFeatures]] = {}
    for object_id, features in views:
        grouped.setdefault(object_id, []).append(features)
    if not grouped:
        raise ValueError("learn_appearance needs at least one view")
    objects = []
    for object_id in sorted(grouped):
        feats: Sequence[AppearanceFeatures] = grouped[object_id]
        hist = np.mean([f.histogram for f in feats], axis=0)
        hist /= max(float(hist.sum()), 1e-12)
        ext = np.array([f.extents_m for f in feats])
        objects.append(
            ObjectAppearance(
                object_id=object_id,
                n_views=len(feats),
                histogram=tuple(float(v) for v in hist),
                extents_mean_m=_triple(ext.mean(axis=0)),
                extents_std_m=_triple(ext.std(axis=0)),
            )
        )
    return AppearanceModel(objects=tuple(objects), note=note)


def _triple(v: NDArray[np.float64]) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))
