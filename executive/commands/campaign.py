"""``lucy campaign``: many trials, resumable, then the Table-1 report."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from common.errors import InputError

__all__ = ("register",)


def register(
    subparsers: argparse._SubParsersAction[argparse.ArgumentParser], help: str
) -> None:
    """Add the ``campaign`` subcommand.

    Args:
        subparsers: the ``lucy`` subparser collection.
        help: its one line in ``lucy --help`` (from :mod:`executive.cli`).
    """
    parser = subparsers.add_parser(
        "campaign",
        help=help,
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


def _run(args: argparse.Namespace) -> int:
    # Imported here: `lucy --help` and the other subcommands start without them.
    import functools

    from executive.campaign import (
        load_campaign,
        plan_trials,
        run_campaign,
        run_campaign_trial,
        write_report,
    )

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
        trial_fn=functools.partial(run_campaign_trial, keep_rrd=args.rrd),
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
