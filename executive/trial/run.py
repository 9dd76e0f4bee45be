"""One trial: a task tree on a scene with an object and a seed, judged after.

:func:`run_trial` resets the rig to the request's seed, builds the tree, ticks it in
lockstep with the simulation (:class:`executive.runner.Runner`), lets the sim run on
for the referee's hold check (through the same runner; a tree that ended holding
an object goes on watching its grip then, :mod:`executive.trial.grip_watch`, and a
drop it senses is the trial's failure), has the referee judge the
outcome (:class:`executive.trial.judge.TrialJudge`) and returns the typed
:class:`executive.trial.record.TrialRecord`; with ``request.rrd`` set it also writes
a Rerun recording of the whole run.

The tree file is read once (:func:`load_trial_tree`; pass the spec on to
:func:`run_trial`), the scene and object are named once (in the request; a rig
built for another pair is refused), and the faults are applied in one place
(:mod:`executive.trial.faults`).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from pathlib import Path

from common import REPO_ROOT
from executive.recording.motion_trace import MotionTrace
from executive.runner import Runner, RunObserver, RunSettings, SimClock
from executive.trees.builder import build_tree
from executive.trees.loader import load_tree
from executive.trees.registry import default_registry
from executive.trees.spec import TreeSpec
from executive.trees.success import Held
from executive.trial.faults import fault_observers, faulty_placement, faulty_robot
from executive.trial.grip_watch import GripWatch
from executive.trial.judge import JudgeParams, TrialJudge
from executive.trial.record import PlacementRecord, TrialRecord
from executive.trial.request import TrialRequest
from executive.trial.rig import Rig, cached_rig
from executive.trial.seeds import TrialStreams
from skills.context import SkillContext

__all__ = ("load_trial_tree", "run_trial")


def load_trial_tree(request: TrialRequest) -> TreeSpec:
    """Read and validate the request's tree with its arguments (no simulation).

    A tree that declares an ``object`` argument gets the trial's object for it
    unless the request sets it (``fetch.yaml`` looks for the object by name).

    Args:
        request: the trial.

    Returns:
        The validated tree.

    Raises:
        common.InputError: a bad task file or argument.
    """
    registry = default_registry()
    args = request.args_dict
    spec = load_tree(request.task, registry=registry, args=args)
    if "object" in spec.args and "object" not in args:
        spec = load_tree(
            request.task, registry=registry, args={**args, "object": request.object}
        )
    return spec


def _relative(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(REPO_ROOT))
    except ValueError:
        return str(path)


def run_trial(
    request: TrialRequest,
    *,
    tree: TreeSpec | None = None,
    rig: Rig | None = None,
    observers: Sequence[RunObserver] = (),
) -> TrialRecord:
    """Run one trial and judge it.

    Args:
        request: what to run.
        tree: the request's tree from :func:`load_trial_tree` (default: read it
            now, before the simulation is touched).
        rig: the rig to use (default: this process's cached rig for the request's
            scene and object).
        observers: more run observers (a progress bar, a video); they must only
            read, like the recorders, so the trial computes the same.

    Returns:
        The trial's record.

    Raises:
        common.InputError: a bad task file, scene, object or argument.
        ValueError: ``rig`` was built for another scene or object than the
            request names.
    """
    wall_start = time.perf_counter()
    registry = default_registry()
    # Validate the tree before touching the simulation: bad input fails fast.
    spec = tree if tree is not None else load_trial_tree(request)
    library = None if request.library is None else str(request.library)
    rig = rig or cached_rig(request.scene, request.object, library)
    if (rig.scene, rig.object, rig.library) != (request.scene, request.object, library):
        raise ValueError(
            f"the rig was built for {rig.scene}/{rig.object} (library "
            f"{rig.library}), the request names {request.scene}/{request.object} "
            f"(library {library})"
        )
    sim = rig.sim
    streams = TrialStreams.from_seed(request.seed)
    reset = sim.reset(streams.placement, placement=faulty_placement(request.faults))
    robot = faulty_robot(rig.robot, request.faults)
    robot.hsr.seed_sensing(streams.sensing)
    root = build_tree(spec, registry)
    context = SkillContext(clock=SimClock(sim), rng=streams.skills_rng(), robot=robot)
    judge = TrialJudge(robot.hsr, rig.referee, JudgeParams())
    trace = MotionTrace(robot.server)
    watchers: list[RunObserver] = [
        *fault_observers(sim, request.faults),
        judge,
        trace,
        *observers,
    ]
    recording = None
    if request.rrd is not None:
        # Imported here: Rerun takes half a second to import, and only a run that
        # writes a recording needs it.
        from executive.recording.trial_recording import open_trial_recording

        # The recorders only read the Sim: a recorded run computes the same.
        opened = open_trial_recording(
            request.rrd,
            recording_id=f"{spec.name}-{request.scene}-{request.object}-{request.seed}",
            root=root,
            sim=sim,
            robot=robot,
            referee=rig.referee,
            trace=trace,
        )
        recording = opened.recording
        watchers += opened.observers
    try:
        runner = Runner(
            root,
            sim=sim,
            context=context,
            settings=RunSettings(
                budget_s=request.budget_s, tick_rate_hz=request.tick_rate_hz
            ),
            observers=watchers,
        )
        result = runner.run()
        # Holding an object, the robot goes on sensing its grip while it keeps
        # still for the referee: a drop then is the slip it reports.
        watch = (
            GripWatch(robot.hsr)
            if result.succeeded and isinstance(spec.success, Held)
            else None
        )
        runner.hold(judge.hold_s, None if watch is None else watch.check)
        dropped = None if watch is None else watch.failure
        verdict = judge.verdict(spec.success)
        if recording is not None:
            if dropped is not None:
                recording.set_time(dropped.sim_time_s)
                recording.text("events/robot", dropped.message, level="WARN")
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
    placement = reset.placement
    return TrialRecord(
        trial_id=request.trial_id,
        index=request.index,
        task=_relative(request.task),
        tree=spec.name,
        scene=request.scene,
        object=request.object,
        seed=request.seed,
        status="success" if result.succeeded and dropped is None else "failure",
        failure=result.failure if dropped is None else dropped,
        failures_seen=(
            result.failures_seen
            if dropped is None
            else (*result.failures_seen, dropped)
        ),
        recoveries=result.recoveries,
        referee=verdict,
        sim_time_s=round(result.sim_time_s, 3),
        wall_time_s=round(time.perf_counter() - wall_start, 3),
        run_wall_time_s=round(result.wall_time_s, 3),
        ticks=result.ticks,
        base_travel_m=verdict.base_travel_m,
        placement=PlacementRecord(
            x_from_near_edge_m=round(placement.x_from_near_edge_m, 4),
            y_m=round(placement.y_m, 4),
            yaw_rad=round(placement.yaw_rad, 4),
        ),
        paths=trace.paths(),
        detections=judge.detections,
        faults=request.faults,
        rrd=None if request.rrd is None else str(request.rrd),
        args=request.args,
        budget_s=request.budget_s,
        tick_rate_hz=request.tick_rate_hz,
        library=None if request.library is None else _relative(request.library),
        grasp_plan=judge.grasp_plan,
    )
