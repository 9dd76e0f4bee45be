"""``lucy campaign`` and ``lucy report``: many trials, then the Table-1 report."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from common.errors import InputError
from executive.campaign.campaign import load_campaign, plan_trials, run_campaign
from executive.campaign.report import write_report
from executive.campaign.worker import run_campaign_trial

__all__ = ("register",)


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``campaign`` and ``report`` subcommands.

    Args:
        subparsers: the ``lucy`` subparser collection.
    """
    parser = subparsers.add_parser(
        "campaign",
        help="run a campaign of trials (resumable) and write its report",
        description=(
            "Run every trial of a campaign file not yet in DIR/trials.jsonl, on a "
            "local process pool or on Ray, appending each result as it finishes; "
            "then write DIR/report.md with plots. Run it again to resume."
        ),
    )
    parser.add_argument("file", type=Path, help="the campaign YAML file")
    parser.add_argument("--out", type=Path, required=True, help="output directory")
    parser.add_argument(
        "--workers",
        type=int,
        default=min(2, os.cpu_count() or 1),
        help="parallel workers (default: up to 2)",
    )
    parser.add_argument(
        "--backend",
        choices=("process", "ray"),
        default="process",
        help="local process pool (default) or Ray",
    )
    parser.add_argument(
        "--address", help="Ray cluster address (default: start a local Ray)"
    )
    parser.add_argument(
        "--rrd",
        choices=("none", "failed", "all"),
        default="failed",
        help="keep a Rerun recording per trial: none, failed only (default), all",
    )
    parser.add_argument(
        "--limit", type=int, help="run only the first N trials (a quick look)"
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.set_defaults(func=_run)

    report = subparsers.add_parser(
        "report",
        help="write the report of a campaign directory again",
        description="Write DIR/report.md and its plots from DIR/trials.jsonl.",
    )
    report.add_argument("dir", type=Path, help="the campaign's output directory")
    report.add_argument(
        "--campaign", type=Path, help="the campaign file (rows, reference numbers)"
    )
    report.set_defaults(func=_report)


def _run(args: argparse.Namespace) -> int:
    spec = load_campaign(args.file)
    if args.address is not None and args.backend != "ray":
        raise InputError("--address needs --backend ray")
    trials = plan_trials(spec, args.file, out_dir=args.out, rrd_policy=args.rrd)
    if args.limit is not None:
        if args.limit < 1:
            raise InputError(f"--limit must be at least 1, got {args.limit}")
        trials = trials[: args.limit]
    summary = run_campaign(
        trials,
        args.out,
        trial_fn=run_campaign_trial,
        workers=args.workers,
        backend=args.backend,
        address=args.address,
        progress=not args.no_progress,
    )
    report = write_report(args.out, spec)
    rate = summary.ran / summary.wall_time_s if summary.wall_time_s > 0 else 0.0
    print(
        f"{spec.name}: {summary.ran} trials run ({summary.skipped} already done, "
        f"{summary.errors} errors) in {summary.wall_time_s:.1f} s "
        f"({rate:.2f} trials/s on {args.workers} worker(s), {args.backend})"
    )
    print(f"results: {summary.results_path}")
    print(f"report: {report}")
    return 1 if summary.errors else 0


def _report(args: argparse.Namespace) -> int:
    if not (args.dir / "trials.jsonl").exists():
        raise InputError(
            f"{args.dir} has no trials.jsonl", fix="Give a campaign's --out directory"
        )
    spec = load_campaign(args.campaign) if args.campaign is not None else None
    print(f"report: {write_report(args.dir, spec)}")
    return 0
