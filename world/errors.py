"""Errors raised by ``world``: one base, specific subclasses that carry data."""

from __future__ import annotations

from common.errors import ConfigError, InputError
from common.errors import UnknownNameError as CommonUnknownNameError

__all__ = (
    "ControllerPeriodError",
    "PlacementError",
    "UnknownNameError",
    "WorldConfigError",
    "WorldError",
)


class WorldError(Exception):
    """Base of every error raised by ``world``.

    Errors that describe bad user input also derive from
    :class:`common.errors.InputError`, which the command line reports with exit
    code 2.
    """


class UnknownNameError(WorldError, CommonUnknownNameError):
    """A scene, object, robot, joint, frame or configuration name that does not exist.

    See :class:`common.errors.UnknownNameError` for the arguments.
    """


class WorldConfigError(WorldError, ConfigError):
    """A robot, scene or object file that parses but cannot be built."""


class ControllerPeriodError(WorldError, InputError):
    """A controller or duration that is not a whole number of physics steps.

    Args:
        what: the controller or quantity ("controller HSRDrivers", "duration").
        period_s: the period or duration given [s].
        timestep_s: the physics timestep [s].

    Attributes:
        what, period_s, timestep_s: as given.
    """

    def __init__(self, what: str, period_s: float, timestep_s: float) -> None:
        self.what = what
        self.period_s = period_s
        self.timestep_s = timestep_s
        super().__init__(
            f"{what} has period {period_s!r} s, which is not a positive whole "
            f"multiple of the physics timestep {timestep_s!r} s",
            fix=(
                "Choose a period that is k * timestep for an integer k >= 1, or "
                "change physics.timestep_s in the scene file"
            ),
        )


class PlacementError(WorldError):
    """No collision-free object pose was found in the scene's placement region.

    Args:
        object_name: the object being placed.
        scene_name: the scene it was placed in.
        attempts: how many poses were sampled and rejected.
        seed: the seed of the reset.

    Attributes:
        object_name, scene_name, attempts, seed: as given.
    """

    def __init__(
        self, object_name: str, scene_name: str, attempts: int, seed: int | None
    ) -> None:
        self.object_name = object_name
        self.scene_name = scene_name
        self.attempts = attempts
        self.seed = seed
        super().__init__(
            f"could not place {object_name!r} in scene {scene_name!r} without "
            f"interpenetration after {attempts} attempts (seed {seed}). Remedies: "
            "enlarge placement.x_from_near_edge_m / placement.y_m in the scene file, "
            "remove or move obstacles that cover the region, or raise "
            "placement.max_attempts"
        )
