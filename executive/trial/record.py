"""The trial record: a frozen, typed account of one trial, and its JSON form.

:func:`executive.trial.run.run_trial` returns a :class:`TrialRecord`; ``lucy run
--json`` writes its :meth:`TrialRecord.to_json`, a campaign appends one JSON line
per trial to ``trials.jsonl``, and reports, replays and tests read them back with
:func:`record_from_json`. A campaign trial that crashed is a :class:`TrialError`
instead. Numbers are rounded when the record is made, so a record and its JSON
form hold the same values and ``from_json(to_json(r)) == r``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, Literal

from common import REPO_ROOT
from common.version import __version__, source_commit
from executive.recording.motion_trace import MotionPaths
from executive.trees.args import ArgValue
from executive.trial.request import Faults, TrialRequest
from skills.failure import Failure, RecoveryAttempt

__all__ = (
    "DetectionCheck",
    "PlacementRecord",
    "Provenance",
    "TrialError",
    "TrialRecord",
    "Verdict",
    "failure_from_json",
    "record_from_json",
)

TrialStatus = Literal["success", "failure"]


def failure_from_json(data: Mapping[str, Any]) -> Failure:
    """Read a :class:`skills.Failure` written by ``Failure.as_json``.

    Args:
        data: ``{"reason", "node", "sim_time", "message"}``.
    """
    return Failure.from_json(data)


def _vector(values: Sequence[float]) -> tuple[float, ...]:
    return tuple(float(v) for v in values)


@dataclass(frozen=True, slots=True, kw_only=True)
class Verdict:
    """The referee's judgement of one trial (ground truth, after the hold check).

    Attributes:
        success: the trial succeeded by the task's criterion.
        reason: why not (``collision``, ``slip``, ``not_grasped``,
            ``knocked_over``, ``not_placed``), or ``None``.
        held_at_end: both fingers on the object and the table not, at the end.
        ever_held: the object was held at some tick.
        max_table_force_N: largest robot-environment (table, floor, obstacle)
            contact force [N].
        base_travel_m: distance the base travelled [m].
        object_moved_m: how far the object moved from its start [m].
        objects_moved: a tidy-up's objects that stand on the target surface at
            the end (``None`` for other tasks).
        objects_to_move: a tidy-up's objects that stood on the surface to clear.
        navigation_collisions: in a room, times the base touched anything
            (``None`` in the single-table scenes).
        max_base_contact_N: the largest contact force on the base [N].
        objects: in a room, each object's ``(body, start surface, end
            surface)``.
    """

    success: bool
    reason: str | None
    held_at_end: bool
    ever_held: bool
    max_table_force_N: float
    base_travel_m: float
    object_moved_m: float
    objects_moved: int | None = None
    objects_to_move: int | None = None
    navigation_collisions: int | None = None
    max_base_contact_N: float | None = None
    objects: tuple[tuple[str, str | None, str | None], ...] = ()

    def to_json(self) -> dict[str, Any]:
        """The verdict as JSON-able values (a room's fields only in a room)."""
        out: dict[str, Any] = {
            "success": self.success,
            "reason": self.reason,
            "held_at_end": self.held_at_end,
            "ever_held": self.ever_held,
            "max_table_force_N": self.max_table_force_N,
            "base_travel_m": self.base_travel_m,
            "object_moved_m": self.object_moved_m,
        }
        if self.navigation_collisions is not None:
            out |= {
                "objects_moved": self.objects_moved,
                "objects_to_move": self.objects_to_move,
                "navigation_collisions": self.navigation_collisions,
                "max_base_contact_N": self.max_base_contact_N,
                "objects": [list(o) for o in self.objects],
            }
        return out

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Verdict:
        """Read a verdict written by :meth:`to_json`."""
        reason = data["reason"]
        return cls(
            success=bool(data["success"]),
            reason=None if reason is None else str(reason),
            held_at_end=bool(data["held_at_end"]),
            ever_held=bool(data["ever_held"]),
            max_table_force_N=float(data["max_table_force_N"]),
            base_travel_m=float(data["base_travel_m"]),
            object_moved_m=float(data["object_moved_m"]),
            objects_moved=data.get("objects_moved"),
            objects_to_move=data.get("objects_to_move"),
            navigation_collisions=data.get("navigation_collisions"),
            max_base_contact_N=data.get("max_base_contact_N"),
            objects=tuple(
                (str(b), None if s is None else str(s), None if e is None else str(e))
                for b, s, e in data.get("objects", ())
            ),
        )


@dataclass(frozen=True, slots=True, kw_only=True)
class DetectionCheck:
    """One detection the robot acted on, checked against ground truth.

    Attributes:
        sim_time_s: when the estimate was written [s].
        estimate_world: the estimated grasp point (3,) [m].
        true_base_world: the object's true base position then (3,) [m].
        error_xy_m: horizontal distance between the two [m].
        table_height_m: the table height perception measured [m].
    """

    sim_time_s: float
    estimate_world: tuple[float, ...]
    true_base_world: tuple[float, ...]
    error_xy_m: float
    table_height_m: float

    def to_json(self) -> dict[str, Any]:
        """The check as JSON-able values."""
        return {
            "sim_time_s": self.sim_time_s,
            "estimate_world": list(self.estimate_world),
            "true_base_world": list(self.true_base_world),
            "error_xy_m": self.error_xy_m,
            "table_height_m": self.table_height_m,
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> DetectionCheck:
        """Read a check written by :meth:`to_json`."""
        return cls(
            sim_time_s=float(data["sim_time_s"]),
            estimate_world=_vector(data["estimate_world"]),
            true_base_world=_vector(data["true_base_world"]),
            error_xy_m=float(data["error_xy_m"]),
            table_height_m=float(data["table_height_m"]),
        )


@dataclass(frozen=True, slots=True, kw_only=True)
class PlacementRecord:
    """Where the object was placed, in the table frame.

    Attributes:
        x_from_near_edge_m: depth from the table edge facing the robot [m].
        y_m: lateral position [m].
        yaw_rad: yaw [rad].
    """

    x_from_near_edge_m: float
    y_m: float
    yaw_rad: float

    def to_json(self) -> dict[str, Any]:
        """The placement as JSON-able values."""
        return {
            "x_from_near_edge_m": self.x_from_near_edge_m,
            "y_m": self.y_m,
            "yaw_rad": self.yaw_rad,
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> PlacementRecord:
        """Read a placement written by :meth:`to_json`."""
        return cls(
            x_from_near_edge_m=float(data["x_from_near_edge_m"]),
            y_m=float(data["y_m"]),
            yaw_rad=float(data["yaw_rad"]),
        )


@dataclass(frozen=True, slots=True, kw_only=True)
class Provenance:
    """What wrote a record: the Lucy version and the source commit.

    Attributes:
        lucy_version: the ``lucy`` version.
        commit: the git commit of the checkout (``+dirty`` with local changes),
            or ``unknown``.
    """

    lucy_version: str
    commit: str

    @classmethod
    def here(cls) -> Provenance:
        """This process's version and commit."""
        return cls(lucy_version=__version__, commit=source_commit())

    def to_json(self) -> dict[str, Any]:
        """As JSON-able values."""
        return {"lucy_version": self.lucy_version, "commit": self.commit}

    @classmethod
    def from_json(cls, data: Mapping[str, Any] | None) -> Provenance:
        """Read provenance (``unknown`` parts for records written without it)."""
        data = data or {}
        return cls(
            lucy_version=str(data.get("lucy_version", "unknown")),
            commit=str(data.get("commit", "unknown")),
        )


@dataclass(frozen=True, slots=True, kw_only=True)
class TrialRecord:
    """One trial, run and judged.

    Attributes:
        trial_id: the campaign's trial id, or ``""`` for a single run.
        index: the trial's number within its campaign cell.
        task: the task tree file (relative to the repository when inside it).
        tree: the tree's name.
        scene: scene name or file.
        object: object id or file.
        seed: the trial's seed.
        status: what the robot reported: ``success`` or ``failure``.
        failure: the robot's typed failure, or ``None``.
        failures_seen: every typed failure of the run, also recovered ones.
        referee: the referee's verdict.
        sim_time_s: sim time of the tree [s].
        wall_time_s: wall time of the whole trial [s] (measured, not compared).
        run_wall_time_s: wall time of the tick loop [s].
        ticks: ticks of the tree.
        base_travel_m: distance the base travelled [m].
        placement: where the object was placed.
        paths: planned and executed hand paths.
        detections: the detections the robot acted on, checked.
        faults: injected faults.
        rrd: the Rerun recording, or ``None``.
        args: the tree's arguments the trial ran with (sorted pairs).
        budget_s: the sim-time budget of the tree [s].
        tick_rate_hz: the tick rate [Hz].
        library: the primitive library file, or ``None`` for the shipped one.
        grasp_plan: the grasp plan the robot acted on (``plan_grasp``: the chosen
            approach, its predicted failure, every approach's prediction), or
            ``None`` without planning.
        recoveries: every recovery a ``recover`` node ran (the failure it
            answered, the branch, sim times, whether it helped).
        provenance: the Lucy version and commit that ran the trial.
    """

    trial_id: str
    index: int
    task: str
    tree: str
    scene: str
    object: str
    seed: int
    status: TrialStatus
    failure: Failure | None
    failures_seen: tuple[Failure, ...]
    referee: Verdict
    sim_time_s: float
    wall_time_s: float
    run_wall_time_s: float
    ticks: int
    base_travel_m: float
    placement: PlacementRecord
    paths: MotionPaths
    detections: tuple[DetectionCheck, ...]
    faults: Faults
    rrd: str | None = None
    args: tuple[tuple[str, ArgValue], ...] = ()
    budget_s: float = 120.0
    tick_rate_hz: float = 10.0
    library: str | None = None
    grasp_plan: Mapping[str, Any] | None = None
    recoveries: tuple[RecoveryAttempt, ...] = ()
    provenance: Provenance = field(default_factory=Provenance.here)

    #: Keys that hold wall times: they differ between runs of the same trial.
    WALL_TIME_KEYS: ClassVar[tuple[str, ...]] = ("wall_time_s", "run_wall_time_s")

    @property
    def succeeded(self) -> bool:
        """Whether the robot reported success."""
        return self.status == "success"

    @property
    def robot_reason(self) -> str | None:
        """The robot's failure reason, or ``None`` when it reported success."""
        if self.succeeded or self.failure is None:
            return None
        return self.failure.reason.value

    @property
    def referee_reason(self) -> str | None:
        """The referee's reason, or ``None`` when the referee judged success."""
        if self.referee.success:
            return None
        return self.referee.reason or "unknown"

    def to_json(self) -> dict[str, Any]:
        """The record as JSON-able values (one line of ``trials.jsonl``)."""
        return {
            "trial_id": self.trial_id,
            "index": self.index,
            "task": self.task,
            "tree": self.tree,
            "scene": self.scene,
            "object": self.object,
            "seed": self.seed,
            "status": self.status,
            "failure": None if self.failure is None else self.failure.as_json(),
            "failures_seen": [f.as_json() for f in self.failures_seen],
            "referee": self.referee.to_json(),
            "sim_time_s": self.sim_time_s,
            "wall_time_s": self.wall_time_s,
            "run_wall_time_s": self.run_wall_time_s,
            "ticks": self.ticks,
            "base_travel_m": self.base_travel_m,
            "placement": self.placement.to_json(),
            "paths": self.paths.to_json(),
            "detections": [d.to_json() for d in self.detections],
            "faults": self.faults.to_json(),
            "rrd": self.rrd,
            "args": dict(self.args),
            "budget_s": self.budget_s,
            "tick_rate_hz": self.tick_rate_hz,
            "library": self.library,
            **(
                {} if self.grasp_plan is None else {"grasp_plan": dict(self.grasp_plan)}
            ),
            **(
                {"recoveries": [r.as_json() for r in self.recoveries]}
                if self.recoveries
                else {}
            ),
            "provenance": self.provenance.to_json(),
        }

    def comparable(self) -> dict[str, Any]:
        """The JSON form without wall times, the recording's path and provenance.

        Two runs of the same request give equal comparable forms.
        """
        data = self.to_json()
        for key in (*self.WALL_TIME_KEYS, "rrd", "provenance"):
            data.pop(key, None)
        return data

    def request(self, *, rrd: Path | None = None) -> TrialRequest:
        """The request that ran this trial, to run it again (``lucy replay``).

        Args:
            rrd: where the new run records, or ``None``.

        Returns:
            The request; the task path is resolved against the repository when
            the record holds it relative to it.
        """
        task = Path(self.task)
        if not task.is_absolute() and not task.is_file():
            task = REPO_ROOT / task
        return TrialRequest(
            task=task,
            scene=self.scene,
            object=self.object,
            seed=self.seed,
            args=self.args,
            budget_s=self.budget_s,
            tick_rate_hz=self.tick_rate_hz,
            faults=self.faults,
            trial_id=self.trial_id,
            index=self.index,
            rrd=rrd,
            library=None if self.library is None else Path(self.library),
        )

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> TrialRecord:
        """Read a record written by :meth:`to_json`.

        Raises:
            KeyError: a required key is missing.
            ValueError: a value has the wrong form.
        """
        status = str(data["status"])
        if status not in ("success", "failure"):
            raise ValueError(f"status {status!r} is not success or failure")
        failure = data["failure"]
        return cls(
            trial_id=str(data.get("trial_id", "")),
            index=int(data.get("index", 0)),
            task=str(data["task"]),
            tree=str(data["tree"]),
            scene=str(data["scene"]),
            object=str(data["object"]),
            seed=int(data["seed"]),
            status="success" if status == "success" else "failure",
            failure=None if failure is None else failure_from_json(failure),
            failures_seen=tuple(failure_from_json(f) for f in data["failures_seen"]),
            referee=Verdict.from_json(data["referee"]),
            sim_time_s=float(data["sim_time_s"]),
            wall_time_s=float(data["wall_time_s"]),
            run_wall_time_s=float(data["run_wall_time_s"]),
            ticks=int(data["ticks"]),
            base_travel_m=float(data["base_travel_m"]),
            placement=PlacementRecord.from_json(data["placement"]),
            paths=MotionPaths.from_json(data["paths"]),
            detections=tuple(DetectionCheck.from_json(d) for d in data["detections"]),
            faults=Faults.from_json(data["faults"]),
            rrd=None if data.get("rrd") is None else str(data["rrd"]),
            args=_args(data.get("args") or {}),
            budget_s=float(data.get("budget_s", 120.0)),
            tick_rate_hz=float(data.get("tick_rate_hz", 10.0)),
            library=None if data.get("library") is None else str(data["library"]),
            grasp_plan=data.get("grasp_plan"),
            recoveries=tuple(
                RecoveryAttempt.from_json(r) for r in data.get("recoveries", ())
            ),
            provenance=Provenance.from_json(data.get("provenance")),
        )


@dataclass(frozen=True, slots=True, kw_only=True)
class TrialError:
    """A campaign trial that raised or whose worker died: no result, the reason.

    Attributes:
        trial_id: the campaign's trial id.
        index: the trial's number within its cell.
        scene: scene name.
        object: object id.
        seed: the trial's seed.
        error_type: the exception's class name (``WorkerCrashed`` for a dead
            worker).
        message: the exception's message.
        traceback: the formatted traceback (empty for a dead worker).
        wall_time_s: wall time until the error [s].
    """

    trial_id: str
    index: int
    scene: str
    object: str
    seed: int
    error_type: str
    message: str
    traceback: str = ""
    wall_time_s: float = 0.0

    #: The ``status`` of an error line.
    status: ClassVar[str] = "error"

    def to_json(self) -> dict[str, Any]:
        """The error as JSON-able values (one line of ``trials.jsonl``)."""
        return {
            "trial_id": self.trial_id,
            "index": self.index,
            "scene": self.scene,
            "object": self.object,
            "seed": self.seed,
            "status": "error",
            "error": {
                "type": self.error_type,
                "message": self.message,
                "traceback": self.traceback,
            },
            "wall_time_s": self.wall_time_s,
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> TrialError:
        """Read an error written by :meth:`to_json`."""
        error = data.get("error") or {}
        return cls(
            trial_id=str(data["trial_id"]),
            index=int(data.get("index", 0)),
            scene=str(data.get("scene", "")),
            object=str(data.get("object", "")),
            seed=int(data.get("seed", 0)),
            error_type=str(error.get("type", "")),
            message=str(error.get("message", "")),
            traceback=str(error.get("traceback", "")),
            wall_time_s=float(data.get("wall_time_s", 0.0)),
        )


def _args(data: Mapping[str, Any]) -> tuple[tuple[str, ArgValue], ...]:
    if not isinstance(data, Mapping):
        raise ValueError("args must be a mapping")
    pairs: list[tuple[str, ArgValue]] = []
    for key, value in data.items():
        if not isinstance(value, (str, int, float, bool)):
            raise ValueError(f"argument {key!r} is not a scalar")
        pairs.append((str(key), value))
    return tuple(sorted(pairs))


def record_from_json(data: Mapping[str, Any]) -> TrialRecord | TrialError:
    """Read one line of ``trials.jsonl`` (or a ``lucy run --json`` file).

    Args:
        data: the decoded JSON object.

    Returns:
        A :class:`TrialError` for ``status: error``, else a :class:`TrialRecord`.

    Raises:
        KeyError: a required key is missing.
        ValueError: a value has the wrong form.
    """
    if data.get("status") == "error":
        return TrialError.from_json(data)
    return TrialRecord.from_json(data)
