"""``Target``: what the robot knows about a place to act at, on the blackboard."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from world import RGBDFrame
from world.perception import Detection

__all__ = ("Target",)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Target:
    """A point on a surface to grasp at or put down at, from the robot's senses.

    Attributes:
        position_world: the grasp (or place) point, (3,) [m], world frame.
        table_height_m: height of the supporting surface there [m].
        size_m: extents of the object there (long side, short side, height) [m],
            as perceived; zeros for an empty place.
        near_edge_world: a point on the surface's near edge straight ahead of the
            base when it was seen, (3,) [m], or ``None`` when the edge was not in
            view.
        detection: the perception result it came from, for logging (``None`` for
            a place target computed from another target).
        frame: the RGB-D frame it was detected in, for logging.
        chosen: how ``detect`` chose it among the objects in view: ``largest``,
            ``nearest`` (to the base), or the object id asked for; a later
            ``detect`` without its own choice (a recovery looking again) looks
            for the same object the same way.
    """

    position_world: NDArray[np.float64]
    table_height_m: float
    size_m: NDArray[np.float64]
    near_edge_world: NDArray[np.float64] | None = None
    detection: Detection | None = None
    frame: RGBDFrame | None = None
    chosen: str = "largest"

    def __post_init__(self) -> None:
        """Freeze the arrays."""
        for name in ("position_world", "size_m", "near_edge_world"):
            value = getattr(self, name)
            if value is not None:
                arr = np.array(value, dtype=np.float64)
                arr.setflags(write=False)
                object.__setattr__(self, name, arr)
