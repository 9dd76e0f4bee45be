"""``StallDetector``: has a goal's error stopped shrinking?

Follow-motion and arm-configuration goals both end when, after their motion's
nominal end, the error to the goal shrank less than a threshold over a sliding
window of sim time (``stall_window_s`` of the robot file). What the stall means is
the executor's to decide: a joint at its limit, the edge of the workspace, a
blocked joint.
"""

from __future__ import annotations

from collections import deque

__all__ = ("StallDetector",)

#: Slack on the window's ends, so a window of whole control periods is not lost to
#: rounding of the sim time [s].
_TIME_SLACK_S = 1e-9


class StallDetector:
    """Progress of an error over a sliding window of sim time.

    Args:
        window_s: length of the window [s].
        min_progress: the error must shrink by at least this over the window
            [m or rad, as the error].

    Raises:
        ValueError: ``window_s`` or ``min_progress`` is not positive.
    """

    def __init__(self, window_s: float, min_progress: float) -> None:
        if window_s <= 0.0 or min_progress <= 0.0:
            raise ValueError(
                f"window_s ({window_s}) and min_progress ({min_progress}) must be "
                "positive"
            )
        self._window_s = window_s
        self._min_progress = min_progress
        self._samples: deque[tuple[float, float]] = deque()

    def stalled(self, time_s: float, error: float) -> bool:
        """Record the error now; whether it shrank too little over the window.

        Only the samples recorded through this method count: the window starts
        at the first call, and a stall needs a whole window of samples.

        Args:
            time_s: sim time [s], not decreasing between calls.
            error: the error now [m or rad].

        Returns:
            True when samples span the whole window and the oldest of them is
            less than ``min_progress`` above ``error``.
        """
        self._samples.append((time_s, error))
        window = self._window_s
        while self._samples and self._samples[0][0] < time_s - window - _TIME_SLACK_S:
            self._samples.popleft()
        t_first, e_first = self._samples[0]
        return (
            time_s - t_first >= window - _TIME_SLACK_S
            and e_first - error < self._min_progress
        )
