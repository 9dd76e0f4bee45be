"""What perception returns: a :class:`Detection`, or :class:`NotDetected`.

Not finding the object is an outcome, not an error: :meth:`Perception.detect
<world.perception.Perception.detect>` returns :class:`NotDetected` with a reason
and never raises for it. A detect skill maps it to the failure reason
``not_detected`` (:attr:`NotDetected.failure_reason`).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import ClassVar, Literal

import numpy as np
from numpy.typing import NDArray

from world.perception.box import OrientedBox
from world.perception.plane import Plane

__all__ = ("CentroidCorrection", "Detection", "NotDetected", "NotDetectedReason")

#: How :attr:`Detection.position_world` is obtained from the visible points:
#: ``"none"``: eq. (8), the mean of the visible points (the paper's estimate);
#: ``"extent"``: the centre of the standing box fitted to them, which removes the
#: bias of averaging only the surface the camera sees.
CentroidCorrection = Literal["none", "extent"]


class NotDetectedReason(enum.StrEnum):
    """Why no object was detected."""

    #: The frame has too few depth returns to search.
    NO_DEPTH = "no_depth"
    #: No horizontal plane large enough to be a supporting surface is in view.
    NO_SUPPORT = "no_support"
    #: The surface is in view, but nothing stands on it.
    NO_OBJECT = "no_object"
    #: Objects stand on it, but none matches the requested object.
    TARGET_NOT_FOUND = "target_not_found"


@dataclass(frozen=True, slots=True, kw_only=True)
class NotDetected:
    """No object found: an outcome that a detect skill reports as a failure.

    Attributes:
        reason: why.
        message: one sentence with the facts, for the failure record.
        time_s: sim time of the frame [s].
        target: the object asked for, if any.
        n_candidates: objects found on the surface (0 unless the target did not
            match any of them).
        table_height_m: height of the supporting surface when one was found [m].
        failure_reason: the value of the skills' ``FailureReason`` this maps to.
    """

    failure_reason: ClassVar[str] = "not_detected"

    reason: NotDetectedReason
    message: str
    time_s: float
    target: str | None = None
    n_candidates: int = 0
    table_height_m: float | None = None


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Detection:
    """An object found on a supporting surface, in the world frame.

    Attributes:
        time_s: sim time of the frame [s].
        position_world: the object's position for grasping, (3,) [m]:
            ``centroid_world`` or ``box.center_world`` as ``correction`` says.
        centroid_world: eq. (8), the mean of the visible points, (3,) [m]; biased
            towards the camera and upwards (docs/perception.md).
        box: the standing box fitted to the visible points (centre, size, yaw).
        table_height_m: height of the supporting surface under the object [m].
        plane: the supporting plane.
        correction: how ``position_world`` was obtained.
        n_points: visible points of the object on the pixel grid.
        label: the object id it was identified as, or ``None`` without an
            appearance model.
        score: match confidence in (0, 1] (``exp(-cost)``), 1.0 without a model.
        n_candidates: objects found on the surface.
        points_world: the object's visible points, (n_points, 3) [m], for logging.
        rgb: their colours, ``uint8 (n_points, 3)``.
        cut_off: the image borders the object's pixels touch (``"top"``,
            ``"bottom"``, ``"left"``, ``"right"``): part of it may lie outside
            the view, and its box is then short on that side.
        others: the boxes of the other objects on the surface in view (the
            neighbours a grasp must not hit).
    """

    time_s: float
    position_world: NDArray[np.float64]
    centroid_world: NDArray[np.float64]
    box: OrientedBox
    table_height_m: float
    plane: Plane
    correction: CentroidCorrection
    n_points: int
    label: str | None
    score: float
    n_candidates: int
    points_world: NDArray[np.float64]
    rgb: NDArray[np.uint8]
    cut_off: tuple[str, ...] = ()
    others: tuple[OrientedBox, ...] = ()

    def __post_init__(self) -> None:
        for name in ("position_world", "centroid_world", "points_world", "rgb"):
            getattr(self, name).setflags(write=False)

    @property
    def height_above_table_m(self) -> float:
        """Height of ``position_world`` above the supporting surface [m]."""
        return float(self.position_world[2] - self.table_height_m)
