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
    to the detections of the perception all skills share, the empty table and the
    object set aside to the placement at reset, the pull on the object as the
    trial runs. A raised shelf under the path is a scene
    (``configs/scenes/dining_table_glass_shelf.yaml``), not a fault.

    Attributes:
        pose_offset_m: added to every position perception reports, (x, y, z) in
            the world [m]: a wrong pose estimate.
        pose_offset_detections: only the first this many detections are off
            (0: every one): a wrong estimate that a second look corrects.
        empty_table: put the object out of sight (on the floor behind the robot).
        object_y_m: put the object on the table 0.15 m from its near edge at
            this sideways position (left positive) instead of the seeded place,
            e.g. outside the camera's first view [m]; ``None``: seeded.
        pull_N: pull the object down with this force [N], ``pull_delay_s``
            after the robot starts to retreat with it (the first ``retreat``
            node entered after a ``grasp``), for ``pull_s``: the object pulled
            from the gripper, a slip.
        pull_s: how long the pull lasts [s].
        pull_delay_s: how long after the retreat starts it begins [s].
        slippery: during the pull's window, scale the object's friction by this
            factor (1: off): the grip gives way without a force on the wrist,
            as a wet or greasy object would.
    """

    pose_offset_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    pose_offset_detections: int = 0
    empty_table: bool = False
    object_y_m: float | None = None
    pull_N: float = 0.0
    pull_s: float = 0.5
    pull_delay_s: float = 0.0
    slippery: float = 1.0

    def __post_init__(self) -> None:
        """Validate ranges."""
        if self.pose_offset_detections < 0:
            raise ValueError("pose_offset_detections must be >= 0")
        if self.pull_N < 0.0 or self.pull_s <= 0.0 or self.pull_delay_s < 0.0:
            raise ValueError("pull_N and pull_delay_s must be >= 0 and pull_s > 0")
        if not 0.0 < self.slippery <= 1.0:
            raise ValueError("slippery must be in (0, 1]")
        if self.empty_table and self.object_y_m is not None:
            raise ValueError("empty_table and object_y_m both place the object")

    @property
    def pulls(self) -> bool:
        """Whether the held object is pulled or made slippery as the robot retreats."""
        return self.pull_N > 0.0 or self.slippery < 1.0

    @property
    def any(self) -> bool:
        """Whether any fault is on."""
        return (
            self.empty_table
            or self.object_y_m is not None
            or self.pull_N > 0.0
            or self.slippery < 1.0
            or any(v != 0.0 for v in self.pose_offset_m)
        )

    def to_json(self) -> dict[str, Any]:
        """The faults as JSON-able values.

        The fields added after the first records were written appear only when
        they are on, so the records of earlier trials read and compare as before.
        """
        data: dict[str, Any] = {
            "pose_offset_m": list(self.pose_offset_m),
            "empty_table": self.empty_table,
        }
        if self.pose_offset_detections:
            data["pose_offset_detections"] = self.pose_offset_detections
        if self.object_y_m is not None:
            data["object_y_m"] = self.object_y_m
        if self.pulls:
            data["pull_N"] = self.pull_N
            data["pull_s"] = self.pull_s
            data["pull_delay_s"] = self.pull_delay_s
            data["slippery"] = self.slippery
        return data

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Faults:
        """Read faults written by :meth:`to_json` (absent fields are off)."""
        offset = tuple(float(v) for v in data.get("pose_offset_m", (0.0, 0.0, 0.0)))
        aside = data.get("object_y_m")
        return cls(
            pose_offset_m=(offset[0], offset[1], offset[2]),
            pose_offset_detections=int(data.get("pose_offset_detections", 0)),
            empty_table=bool(data.get("empty_table", False)),
            object_y_m=None if aside is None else float(aside),
            pull_N=float(data.get("pull_N", 0.0)),
            pull_s=float(data.get("pull_s", 0.5)),
            pull_delay_s=float(data.get("pull_delay_s", 0.0)),
            slippery=float(data.get("slippery", 1.0)),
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
