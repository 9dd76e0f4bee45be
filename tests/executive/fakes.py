"""A fake simulation: integer physics steps, so its time is exact and checkable."""

from __future__ import annotations


class FakeSim:
    """Steps a counter; ``advance`` accepts whole steps only, like world.Sim."""

    def __init__(self, timestep_s: float = 0.002, start_s: float = 0.0) -> None:
        self.timestep_s = timestep_s
        self.start_s = start_s
        self.steps = 0
        self.advances: list[float] = []

    @property
    def time_s(self) -> float:
        return self.start_s + self.steps * self.timestep_s

    def advance(self, duration_s: float) -> None:
        n = round(duration_s / self.timestep_s)
        if abs(n * self.timestep_s - duration_s) > 1e-9:
            raise ValueError(f"{duration_s} s is not a whole number of steps")
        self.advances.append(duration_s)
        self.steps += n
