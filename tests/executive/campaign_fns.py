"""Module-level trial functions for the campaign machinery tests (picklable)."""

from __future__ import annotations

import dataclasses
import os

from executive.recording.motion_trace import MotionPaths
from executive.trial import (
    Faults,
    PlacementRecord,
    TrialRecord,
    TrialRequest,
    Verdict,
)
from skills.failure import Failure, FailureReason


def stand_in_record(request: TrialRequest, *, success: bool) -> TrialRecord:
    """A typed record of a trial that did not run (for the machinery's tests)."""
    failure = (
        None
        if success
        else Failure(
            reason=FailureReason.SLIP, node="grasp", sim_time_s=1.0, message="slip"
        )
    )
    return TrialRecord(
        trial_id=request.trial_id,
        index=request.index,
        task=str(request.task),
        tree="t",
        scene=request.scene,
        object=request.object,
        seed=request.seed,
        status="success" if success else "failure",
        failure=failure,
        failures_seen=() if failure is None else (failure,),
        referee=Verdict(
            success=success,
            reason=None if success else "slip",
            held_at_end=success,
            ever_held=True,
            max_table_force_N=0.0,
            base_travel_m=0.0,
            object_moved_m=0.0,
        ),
        sim_time_s=float(request.seed),
        wall_time_s=0.01,
        run_wall_time_s=0.01,
        ticks=1,
        base_travel_m=0.0,
        placement=PlacementRecord(x_from_near_edge_m=0.1, y_m=0.0, yaw_rad=0.0),
        paths=MotionPaths(),
        detections=(),
        faults=Faults(),
    )


def seeded_trial(trial: TrialRequest) -> TrialRecord:
    """A deterministic outcome from the seed: tests the machinery, not a trial."""
    success = (trial.seed * 7 + len(trial.object)) % 3 != 0
    return stand_in_record(trial, success=success)


def crashing_trial(trial: TrialRequest) -> TrialRecord:
    """Kills its worker process for one trial, raises for another."""
    if trial.trial_id.endswith("/01"):
        os._exit(3)
    if trial.trial_id.endswith("/02"):
        raise RuntimeError("boom in trial 2")
    return seeded_trial(trial)


class Interrupt:
    """Raises KeyboardInterrupt after ``n`` trials, like Ctrl-C mid-campaign."""

    def __init__(self, n: int) -> None:
        self.n = n
        self.calls = 0

    def __call__(self, trial: TrialRequest) -> TrialRecord:
        self.calls += 1
        if self.calls > self.n:
            raise KeyboardInterrupt
        return seeded_trial(trial)


def pid_trial(trial: TrialRequest) -> TrialRecord:
    """Notes which process ran the trial: its pid as the record's tick count."""
    record = seeded_trial(trial)
    return dataclasses.replace(record, ticks=os.getpid())


def threads_trial(trial: TrialRequest) -> TrialRecord:
    """Notes the worker's thread settings (executive.campaign.threads) as its tree."""
    from executive.campaign.threads import THREAD_VARIABLES

    record = seeded_trial(trial)
    settings = ",".join(f"{name}={os.environ.get(name)}" for name in THREAD_VARIABLES)
    return dataclasses.replace(record, tree=settings)
