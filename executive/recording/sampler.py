"""``SimSampler``: a recorder's read-only Sim controller, to sample between ticks.

The runner notifies observers once per tick, and not at all while the judge holds
the robot after the tree (:meth:`executive.runner.Runner.hold`). A recorder that must
see more (forces at the safety stop's rate, the object slipping during the hold)
samples the simulation from inside it: the Sim calls :meth:`SimSampler.update` every
``period_s`` before the physics step, like its other controllers. The sample
function must only read; reading changes nothing the trial computes, so a recorded
and an unrecorded run stay equal.
"""

from __future__ import annotations

from collections.abc import Callable

from world import Sim

__all__ = ("SimSampler",)


class SimSampler:
    """Calls ``sample(time_s)`` every ``period_s`` of sim time while attached.

    Args:
        sim: the simulation to sample.
        period_s: sample period [s], a whole number of physics steps.
        sample: reads the simulation at sim time ``time_s`` [s]; must not write.
    """

    def __init__(
        self, sim: Sim, period_s: float, sample: Callable[[float], None]
    ) -> None:
        self._sim = sim
        self._period_s = float(period_s)
        self._sample = sample

    @property
    def period_s(self) -> float:
        """Sample period [s]."""
        return self._period_s

    def update(self, time_s: float) -> None:
        """Take one sample (called by the Sim).

        Args:
            time_s: sim time [s].
        """
        self._sample(time_s)

    def attach(self) -> None:
        """Start sampling (at the next physics step whose index the period divides).

        Raises:
            world.errors.ControllerPeriodError: the period is not whole physics
                steps.
        """
        self._sim.add_controller(self)

    def detach(self) -> None:
        """Stop sampling (no error if not attached)."""
        self._sim.remove_controller(self)
