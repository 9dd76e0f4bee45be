"""Campaigns: many trials on a process pool or Ray, resumable results, reports.

``spec`` (campaign files and the trials they plan), ``run`` (:func:`run_campaign`
on a process pool or Ray), ``results`` (``trials.jsonl``, appended per trial),
``worker`` (the trial function workers run), ``report`` (report.md with tables and
plots), ``compare`` (two campaigns on the same seeds, paired).
"""

from executive.campaign.compare import PairedCell, PairedComparison, compare_campaigns
from executive.campaign.lock import CampaignLock
from executive.campaign.report import (
    CellStats,
    Interval,
    summarise,
    wilson_interval,
    write_report,
)
from executive.campaign.results import (
    RESULTS_FILE,
    ResultsRead,
    ResultStore,
    TrialResult,
    read_results,
    read_results_checked,
    results_file,
)
from executive.campaign.run import Backend, CampaignSummary, TrialFn, run_campaign
from executive.campaign.spec import (
    CampaignSpec,
    RrdPolicy,
    load_campaign,
    plan_trials,
    recording_path,
    resolve_library,
    resolve_task,
)
from executive.campaign.validate import validate_campaign
from executive.campaign.worker import run_campaign_trial

__all__ = (
    "RESULTS_FILE",
    "Backend",
    "CampaignLock",
    "CampaignSpec",
    "CampaignSummary",
    "CellStats",
    "Interval",
    "PairedCell",
    "PairedComparison",
    "ResultStore",
    "ResultsRead",
    "RrdPolicy",
    "TrialFn",
    "TrialResult",
    "compare_campaigns",
    "load_campaign",
    "plan_trials",
    "read_results",
    "read_results_checked",
    "recording_path",
    "resolve_library",
    "resolve_task",
    "results_file",
    "run_campaign",
    "run_campaign_trial",
    "summarise",
    "validate_campaign",
    "wilson_interval",
    "write_report",
)
