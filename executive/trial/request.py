"""What defines a trial: the task, the scene, the object, the seed, faults, budget.

One :class:`TrialRequest` serves a single ``lucy run``, a campaign's trials and the
tests: a campaign plans its trials as requests (with a ``trial_id``), a worker runs
them and a replay re-runs one from its stored record.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from executive.trees.spec import ArgValue

__all__ = ("Faults", "TrialRequest")


@dataclass(frozen=True, slots=True, kw_only=True)
class Faults:
    """Faults to inject into a trial (all off by default).

    They are applied in one place (:mod:`executive.trial.faults`): the pose offset
    to every detection of the perception all skills share, the empty table to the
    placement at reset.

    Attributes:
        pose_offset_m: added to every position perception reports, (x, y, z) in
            the world [m]: a wrong pose estimate.
        empty_table: put the object out of sight (on the floor behind the robot).
    """

    pose_offset_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    empty_table: bool = False

    @property
    def any(self) -> bool:
        """Whether any fault is on."""
        return self.empty_table or any(v != 0.0 for v in self.pose_offset_m)

    def to_json(self) -> dict[str, Any]:
        """The faults as JSON-able values."""
        return {
            "pose_offset_m": list(self.pose_offset_m),
            "empty_table": self.empty_table,
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Faults:
        """Read faults written by :meth:`to_json`."""
        offset = tuple(float(v) for v in data.get("pose_offset_m", (0.0, 0.0, 0.0)))
        return cls(
            pose_offset_m=(offset[0], offset[1], offset[2]),
            empty_table=bool(data.get("empty_table", False)),
        )


@dataclass(frozen=True, slots=True, kw_only=True)
class TrialRequest:
    """Everything that defines a trial, and where its recording goes.

    The request is a plain picklable value (campaign workers receive it in
    another process); the tree's arguments are kept as sorted ``(name, value)``
    pairs for that reason (:meth:`pairs` builds them from a mapping).

    Attributes:
        task: the task tree file.
        scene: scene name or file; the rig is built for it (named only here).
        object: object id or file.
        seed: the one seed of every random choice of the trial (placement, skills).
        args: the tree's arguments (``--arg NAME=VALUE``), sorted pairs.
        budget_s: sim-time budget of the tree [s].
        tick_rate_hz: how often the tree is ticked [Hz].
        faults: injected faults.
        trial_id: the campaign's id of the trial (``scene/object/index``), or
            ``""`` for a single run.
        index: the trial's number within its campaign cell, from 0.
        rrd: write a Rerun recording here, or ``None``.
        library: a primitive library file of the user's own (``lucy run
            --library``), or ``None`` for the shipped one.
    """

    task: Path
    scene: str
    object: str
    seed: int = 0
    args: tuple[tuple[str, ArgValue], ...] = ()
    budget_s: float = 120.0
    tick_rate_hz: float = 10.0
    faults: Faults = field(default_factory=Faults)
    trial_id: str = ""
    index: int = 0
    rrd: Path | None = None
    library: Path | None = None

    @staticmethod
    def pairs(args: Mapping[str, ArgValue]) -> tuple[tuple[str, ArgValue], ...]:
        """Tree arguments as the sorted pairs :attr:`args` holds.

        Args:
            args: argument name -> value.
        """
        return tuple(sorted((str(k), v) for k, v in args.items()))

    @property
    def args_dict(self) -> dict[str, ArgValue]:
        """The tree's arguments as a mapping."""
        return dict(self.args)
