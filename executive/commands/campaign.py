"""``lucy campaign``: many trials, resumable, then the Table-1 report."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from common.errors import InputError
from executive.commands.arguments import bounded_int, input_file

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
        type=bounded_int(1, 256),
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
        "--limit",
        type=bounded_int(1, 10**7),
        help="run only the first N trials (a quick look)",
    )
    parser.add_argument(
        "--library",
        type=input_file,
        help="a primitive library file of your own for every trial (default: the "
        "campaign file's library:, else configs/primitives/library.yaml)",
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.set_defaults(func=_run)


def _check_out(out: Path) -> None:
    """``--out`` must be a directory Lucy can create or write into."""
    if out.exists() and not out.is_dir():
        raise InputError(
            f"--out {out} is a file, not a directory", fix="Give a directory"
        )
    existing = out
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir() or not os.access(existing, os.W_OK):
        raise InputError(f"--out {out}: {existing} is not writable")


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
    from executive.campaign.provenance import record_run
    from executive.campaign.spec import resolve_library, resolve_task
    from executive.campaign.validate import validate_campaign

    _check_out(args.out)
    if args.address is not None and args.backend != "ray":
        raise InputError("--address needs --backend ray")
    spec = load_campaign(args.file)
    # Every scene, object and the tree with its arguments, before the first trial.
    validate_campaign(spec, args.file, library=args.library)
    trials = plan_trials(
        spec,
        args.file,
        out_dir=args.out,
        rrd_policy=args.rrd,
        library=None if args.library is None else args.library.resolve(),
    )
    if args.limit is not None:
        trials = trials[: args.limit]
    manifest = record_run(
        args.out,
        spec,
        campaign_file=args.file,
        task=resolve_task(spec, args.file),
        library=args.library or resolve_library(spec, args.file),
        workers=args.workers,
        backend=args.backend,
        limit=args.limit,
    )
    summary = run_campaign(
        trials,
        args.out,
        trial_fn=functools.partial(run_campaign_trial, keep_rrd=args.rrd),
        workers=args.workers,
        backend=args.backend,
        address=args.address,
        progress=not args.no_progress,
        manifest=manifest,
    )
    for line in summary.damaged_lines:
        print(
            f"lucy: warning: {summary.results_path}:{line}: damaged line moved to "
            "trials.damaged.jsonl; its trial was run again",
            file=sys.stderr,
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
