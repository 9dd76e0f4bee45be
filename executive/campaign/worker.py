"""The trial function campaigns run in their workers (a picklable module function).

Each worker process keeps its rigs between trials (:func:`executive.trial.cached_rig`),
so a scene is compiled once per process, not once per trial.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from executive.campaign.spec import RrdPolicy
from executive.trial.record import TrialRecord
from executive.trial.request import TrialRequest
from executive.trial.run import run_trial

__all__ = ("run_campaign_trial",)


def run_campaign_trial(
    request: TrialRequest, keep_rrd: RrdPolicy = "failed"
) -> TrialRecord:
    """Run one campaign trial; keep its recording as the campaign asks.

    Bind the policy with ``functools.partial(run_campaign_trial, keep_rrd=...)``
    (still picklable) to pass it as a campaign's trial function.

    Args:
        request: the trial (its ``rrd`` set when the campaign records).
        keep_rrd: ``failed`` deletes the recording of a trial the referee judged
            a success; ``all`` keeps every one; ``none`` records nothing.

    Returns:
        The trial's record (``rrd`` is ``None`` when the recording was not kept).
    """
    if keep_rrd == "none":
        request = dataclasses.replace(request, rrd=None)
    record = run_trial(request)
    if record.rrd is not None and keep_rrd == "failed" and record.referee.success:
        Path(record.rrd).unlink(missing_ok=True)
        record = dataclasses.replace(record, rrd=None)
    return record
