"""Injected perception faults: a pose estimate that is off by a known offset.

Fault injection tests how failures surface and what recovers from them. The fault
lives inside :class:`world.perception.Perception` (its ``faults``), and every
perception a skill derives with :meth:`Perception.with_params` keeps it, so one
setting reaches every detection of the run.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from world.perception.detection import Detection

__all__ = ("PerceptionFaults",)


@dataclass(frozen=True, slots=True, kw_only=True)
class PerceptionFaults:
    """Faults applied to every detection (all off by default).

    Attributes:
        pose_offset_m: added to the position, centroid and box centre of every
            detection, (x, y, z) in the world [m].
        offset_detections: only the first this many detections are shifted (0:
            every one); the count is shared by every perception derived from
            the one that holds these faults, so it counts the run's detections.
    """

    pose_offset_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    offset_detections: int = 0
    _shifted: list[int] = field(default_factory=lambda: [0], compare=False, repr=False)

    @property
    def any(self) -> bool:
        """Whether any fault is on."""
        return any(v != 0.0 for v in self.pose_offset_m)

    def apply(self, detection: Detection) -> Detection:
        """The detection as the faulty sensor reports it.

        Args:
            detection: what perception found.

        Returns:
            The same detection when no fault is on, else a shifted copy.
        """
        if not self.any:
            return detection
        if self.offset_detections and self._shifted[0] >= self.offset_detections:
            return detection
        self._shifted[0] += 1
        offset = np.asarray(self.pose_offset_m, dtype=np.float64)
        box = dataclasses.replace(
            detection.box, center_world=detection.box.center_world + offset
        )
        return dataclasses.replace(
            detection,
            position_world=detection.position_world + offset,
            centroid_world=detection.centroid_world + offset,
            box=box,
        )
