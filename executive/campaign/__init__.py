"""Campaigns: many trials on a process pool or Ray, resumable results, reports.

``campaign`` (campaign files, planning, running, results), ``worker`` (the trial
function workers run), ``report`` (report.md with tables and plots).
"""

from executive.campaign.campaign import (
    Backend,
    CampaignSpec,
    CampaignSummary,
    RrdPolicy,
    TrialFn,
    TrialSpec,
    load_campaign,
    plan_trials,
    read_results,
    run_campaign,
)
from executive.campaign.report import (
    CellStats,
    Interval,
    summarise,
    wilson_interval,
    write_report,
)
from executive.campaign.worker import (
    run_campaign_trial,
)

__all__ = (
    "Backend",
    "CampaignSpec",
    "CampaignSummary",
    "CellStats",
    "Interval",
    "RrdPolicy",
    "TrialFn",
    "TrialSpec",
    "load_campaign",
    "plan_trials",
    "read_results",
    "run_campaign",
    "run_campaign_trial",
    "summarise",
    "wilson_interval",
    "write_report",
)
