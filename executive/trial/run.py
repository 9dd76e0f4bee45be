"""One trial: a task tree on a scene with an object and a seed, judged after.

:func:`run_trial` resets the rig to the seed, builds the tree, ticks it in lockstep
with the simulation (:class:`executive.runner.Runner`), has the referee judge the
outcome (:class:`executive.trial.judge.TrialJudge`) and returns the run's JSON record;
with ``rrd`` set it also writes a Rerun recording of the whole run.

Faults can be injected for testing how failures surface: a pose estimate offset
from what perception saw, or an empty table. A raised table or an obstacle under
the path is a scene file (``extends:`` in ``configs/scenes``), not a fault here.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from common import REPO_ROOT
from executive.recording.blueprint import default_blueprint
from executive.recording.motion_trace import MotionTrace
from executive.recording.run_recording import RunRecording
from executive.recording.tree_recorder import TreeRecorder
from executive.recording.world_recorder import WorldRecorder
from executive.runner import Runner, RunObserver, RunSettings, SimClock
from executive.trees.builder import build_tree
from executive.trees.loader import load_tree
from executive.trees.registry import default_registry
from executive.trial.judge import JudgeParams, TrialJudge
from executive.trial.rig import Rig, cached_rig
from skills.context import RobotHandles, SkillContext
from world import ObjectPlacement
from world.perception import Detection, NotDetected, Perception, PerceptionParams

__all__ = ("Faults", "OffsetPerception", "TrialRequest", "run_trial")

#: Where an empty table's object goes: behind the robot, on the floor [m from the
#: table's near edge, negative is towards the robot and beyond].
_EMPTY_TABLE_X_M = -1.6


@dataclass(frozen=True, slots=True, kw_only=True)
class Faults:
    """Faults to inject into a trial (all off by default).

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


@dataclass(frozen=True, slots=True, kw_only=True)
class TrialRequest:
    """Everything that defines a trial.

    Attributes:
        task: the task tree file.
        scene: scene name or file.
        object: object id or file.
        seed: placement and every random choice of the run.
        args: the tree's arguments (``--arg NAME=VALUE``).
        budget_s: sim-time budget of the tree [s].
        tick_rate_hz: how often the tree is ticked [Hz].
        rrd: write a Rerun recording here, or ``None``.
        faults: injected faults.
    """

    task: Path
    scene: str
    object: str
    seed: int = 0
    args: Mapping[str, Any] = field(default_factory=dict)
    budget_s: float = 120.0
    tick_rate_hz: float = 10.0
    rrd: Path | None = None
    faults: Faults = field(default_factory=Faults)


class OffsetPerception(Perception):
    """Perception whose reported positions are off by a fixed offset (a fault).

    Args:
        inner: the real perception.
        offset_m: added to the position, centroid and box centre (3,) [m].
    """

    def __init__(self, inner: Perception, offset_m: tuple[float, float, float]) -> None:
        super().__init__(inner.params, inner.appearance)
        self._offset = np.asarray(offset_m, dtype=np.float64)

    def with_params(self, params: PerceptionParams) -> Perception:
        """Other settings, the same offset."""
        return OffsetPerception(
            Perception(params, self.appearance), tuple(self._offset)
        )

    def detect(
        self,
        frame: Any,
        *,
        target: str | None = None,
        rng: np.random.Generator,
    ) -> Detection | NotDetected:
        """Detect, then shift what was found."""
        result = super().detect(frame, target=target, rng=rng)
        if not isinstance(result, Detection):
            return result
        import dataclasses

        box = dataclasses.replace(
            result.box, center_world=result.box.center_world + self._offset
        )
        return dataclasses.replace(
            result,
            position_world=result.position_world + self._offset,
            centroid_world=result.centroid_world + self._offset,
            box=box,
        )


def _relative(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(REPO_ROOT))
    except ValueError:
        return str(path)


def run_trial(request: TrialRequest, rig: Rig | None = None) -> dict[str, Any]:
    """Run one trial and judge it.

    Args:
        request: what to run.
        rig: the rig to use (default: this process's cached rig for the scene and
            object).

    Returns:
        The run record (JSON-able): ``status``, ``failure``, ``referee``, ``task``,
        ``scene``, ``object``, ``seed``, ``sim_time_s``, ``wall_time_s``,
        ``base_travel_m``, ``paths``, ``detection`` and more.

    Raises:
        common.InputError: a bad task file, scene, object or argument.
    """
    wall_start = time.perf_counter()
    registry = default_registry()
    # Validate the tree before touching the simulation: bad input fails fast.
    spec = load_tree(request.task, registry=registry, args=_args(request))
    rig = rig or cached_rig(request.scene, request.object)
    sim, robot = rig.sim, rig.robot
    placement = None
    if request.faults.empty_table:
        placement = ObjectPlacement(
            x_from_near_edge_m=_EMPTY_TABLE_X_M, y_m=0.0, yaw_rad=0.0
        )
    reset = sim.reset(request.seed, placement=placement)
    if request.faults.any:
        robot = RobotHandles(
            hsr=robot.hsr,
            server=robot.server,
            perception=OffsetPerception(robot.perception, request.faults.pose_offset_m),
            library=robot.library,
            kinematics=robot.kinematics,
        )
    root = build_tree(spec, registry)
    context = SkillContext(
        clock=SimClock(sim), rng=np.random.default_rng(request.seed), robot=robot
    )
    judge = TrialJudge(sim, robot.hsr, rig.referee, JudgeParams())
    trace = MotionTrace(robot.server)
    observers: list[RunObserver] = [judge, trace]
    recording = None
    if request.rrd is not None:
        request.rrd.parent.mkdir(parents=True, exist_ok=True)
        recording = RunRecording(
            request.rrd,
            recording_id=f"{spec.name}-{request.scene}-{request.object}-{request.seed}",
            blueprint=default_blueprint(),
        )
        observers += [
            TreeRecorder(recording),
            WorldRecorder(recording, robot.hsr, trace, rig.referee),
        ]
    try:
        result = Runner(
            root,
            sim=sim,
            context=context,
            settings=RunSettings(
                budget_s=request.budget_s, tick_rate_hz=request.tick_rate_hz
            ),
            observers=observers,
        ).run()
        verdict = judge.verdict(spec.success)
        if recording is not None:
            recording.set_time(sim.time_s)
            recording.text(
                "events/referee",
                f"referee: {'success' if verdict.success else verdict.reason} "
                f"(held at end {verdict.held_at_end}, max table force "
                f"{verdict.max_table_force_N:.1f} N)",
                level="INFO" if verdict.success else "WARN",
            )
    finally:
        if recording is not None:
            recording.close()
    record: dict[str, Any] = {
        "task": _relative(request.task),
        "tree": spec.name,
        "scene": request.scene,
        "object": request.object,
        "seed": request.seed,
        "status": "success" if result.succeeded else "failure",
        "failure": None if result.failure is None else result.failure.as_json(),
        "failures_seen": [f.as_json() for f in result.failures_seen],
        "referee": verdict.as_json(),
        "sim_time_s": round(result.sim_time_s, 3),
        "wall_time_s": round(time.perf_counter() - wall_start, 3),
        "run_wall_time_s": round(result.wall_time_s, 3),
        "ticks": result.ticks,
        "base_travel_m": round(verdict.base_travel_m, 4),
        "placement": {
            "x_from_near_edge_m": round(reset.placement.x_from_near_edge_m, 4),
            "y_m": round(reset.placement.y_m, 4),
            "yaw_rad": round(reset.placement.yaw_rad, 4),
        },
        "paths": trace.as_json(),
        "detections": verdict.detections,
        "faults": {
            "pose_offset_m": list(request.faults.pose_offset_m),
            "empty_table": request.faults.empty_table,
        },
        "rrd": None if request.rrd is None else str(request.rrd),
    }
    return record


def _args(request: TrialRequest) -> dict[str, Any]:
    return dict(request.args)
