"""The trial function campaigns run in their workers (a picklable module function).

Each worker process keeps its rigs between trials
(:func:`executive.trial.rig.cached_rig`),
so a scene is compiled once per process, not once per trial.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from executive.campaign.campaign import TrialSpec
from executive.trial.run import TrialRequest, run_trial

__all__ = ("run_campaign_trial",)


def run_campaign_trial(trial: TrialSpec) -> dict[str, Any]:
    """Run one campaign trial; keep its recording as the campaign asks.

    Args:
        trial: the trial (task, scene, object, seed, budget, recording policy).

    Returns:
        The run record of :func:`executive.trial.run.run_trial`, with ``trial_id``.
    """
    rrd = (
        Path(trial.rrd)
        if trial.rrd is not None and trial.rrd_policy != "none"
        else None
    )
    record = run_trial(
        TrialRequest(
            task=Path(trial.task),
            scene=trial.scene,
            object=trial.object,
            seed=trial.seed,
            args=dict(trial.args),
            budget_s=trial.max_sim_time_s,
            rrd=rrd,
        )
    )
    if (
        rrd is not None
        and trial.rrd_policy == "failed"
        and record["referee"]["success"]
    ):
        rrd.unlink(missing_ok=True)
        record["rrd"] = None
    record["trial_id"] = trial.trial_id
    return record
