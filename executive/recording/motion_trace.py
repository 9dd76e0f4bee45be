"""``MotionTrace``: the planned and executed hand paths of a run (paper Fig. 6).

A run observer that, after every tick, collects the whole-body server's feedback
of the control steps since the last tick. Only follow-motion goals (primitives and
straight moves) are kept: configuration and base goals have no planned hand path.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from executive.runner import RunResult, RunStart, TickRecord
from world.wholebody.goals import FollowMotionGoal, MotionFeedback
from world.wholebody.server import WholeBodyServer

__all__ = ("MotionPaths", "MotionTrace", "TraceSample")


def _floats(values: Sequence[float]) -> tuple[float, ...]:
    return tuple(float(v) for v in values)


@dataclass(frozen=True, slots=True, kw_only=True)
class MotionPaths:
    """Planned and executed hand paths of the follow-motion goals (paper Fig. 6).

    Attributes:
        t: sample times (n,) [s].
        planned: planned grasp points (n, 3) [m].
        executed: executed grasp points (n, 3) [m].
        max_deviation_m: the largest planned-executed distance [m].
        min_m_cap: the smallest capability coefficient (1.0: the base never
            joined).
    """

    t: tuple[float, ...] = ()
    planned: tuple[tuple[float, ...], ...] = ()
    executed: tuple[tuple[float, ...], ...] = ()
    max_deviation_m: float = 0.0
    min_m_cap: float = 1.0

    def to_json(self) -> dict[str, Any]:
        """The paths as JSON-able values."""
        return {
            "t": list(self.t),
            "planned": [list(p) for p in self.planned],
            "executed": [list(p) for p in self.executed],
            "max_deviation_m": self.max_deviation_m,
            "min_m_cap": self.min_m_cap,
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> MotionPaths:
        """Read paths written by :meth:`to_json`."""
        return cls(
            t=_floats(data.get("t", ())),
            planned=tuple(_floats(p) for p in data.get("planned", ())),
            executed=tuple(_floats(p) for p in data.get("executed", ())),
            max_deviation_m=float(data.get("max_deviation_m", 0.0)),
            min_m_cap=float(data.get("min_m_cap", 1.0)),
        )


@dataclass(frozen=True, slots=True, kw_only=True)
class TraceSample:
    """One control step of a follow-motion goal.

    Attributes:
        feedback: the server's feedback of that step.
        goal_index: which follow-motion goal of the run it belongs to (0, 1, ...).
    """

    feedback: MotionFeedback
    goal_index: int


class MotionTrace:
    """Collects follow-motion feedback of a run, in order.

    Args:
        server: the whole-body server.
    """

    def __init__(self, server: WholeBodyServer) -> None:
        self._server = server
        self.samples: list[TraceSample] = []
        self._goal: object | None = None
        self._seen = 0
        self._goals = -1
        self._new_from = 0

    def on_start(self, start: RunStart) -> None:
        """Start empty."""
        del start
        self.samples = []
        self._goal, self._seen, self._goals, self._new_from = None, 0, -1, 0

    def on_tick(self, record: TickRecord) -> None:
        """Take the feedback of the control steps since the last tick."""
        del record
        self._new_from = len(self.samples)
        goal = self._server.goal
        if not isinstance(goal, FollowMotionGoal):
            self._goal = goal
            return
        history = self._server.feedback_history
        if goal is not self._goal:
            self._goal, self._seen = goal, 0
            self._goals += 1
        for feedback in history[self._seen :]:
            self.samples.append(TraceSample(feedback=feedback, goal_index=self._goals))
        self._seen = len(history)

    def on_finish(self, result: RunResult) -> None:
        """Take the last steps."""
        self.on_tick(result.history[-1])

    @property
    def new_samples(self) -> list[TraceSample]:
        """The samples the latest tick added."""
        return self.samples[self._new_from :]

    def arrays(self) -> dict[str, NDArray[np.float64]]:
        """Times (n,), planned (n, 3), executed (n, 3), m_cap and sigma_min (n,)."""
        fb = [s.feedback for s in self.samples]
        return {
            "t": np.array([f.time_s for f in fb]),
            "planned": np.array([f.planned_world for f in fb]).reshape(-1, 3),
            "executed": np.array([f.executed_world for f in fb]).reshape(-1, 3),
            "m_cap": np.array([f.m_cap for f in fb]),
            "sigma_min": np.array([f.sigma_min for f in fb]),
        }

    def paths(self, max_points: int = 200) -> MotionPaths:
        """The paths, down-sampled to at most ``max_points`` (for the record).

        Times are rounded to 1 ms, positions to 0.1 mm, m_cap to 0.001.
        """
        arrays = self.arrays()
        n = len(arrays["t"])
        if not n:
            return MotionPaths()
        keep: list[int] = np.unique(
            np.linspace(0, n - 1, min(n, max_points)).astype(int)
        ).tolist()
        deviation = float(
            np.max(np.linalg.norm(arrays["planned"] - arrays["executed"], axis=1))
        )
        return MotionPaths(
            t=tuple(round(float(arrays["t"][i]), 3) for i in keep),
            planned=tuple(
                tuple(round(float(v), 4) for v in arrays["planned"][i]) for i in keep
            ),
            executed=tuple(
                tuple(round(float(v), 4) for v in arrays["executed"][i]) for i in keep
            ),
            max_deviation_m=round(deviation, 4),
            min_m_cap=round(float(np.min(arrays["m_cap"])), 3),
        )
