"""``lucy report``: write a campaign directory's report again from its results."""

from __future__ import annotations

import argparse
from pathlib import Path

from common.errors import InputError

__all__ = ("register",)


def register(
    subparsers: argparse._SubParsersAction[argparse.ArgumentParser], help: str
) -> None:
    """Add the ``report`` subcommand.

    Args:
        subparsers: the ``lucy`` subparser collection.
        help: its one line in ``lucy --help`` (from :mod:`executive.cli`).
    """
    parser = subparsers.add_parser(
        "report",
        help=help,
        description="Write DIR/report.md and its plots from DIR/trials.jsonl.",
    )
    parser.add_argument("dir", type=Path, help="the campaign's output directory")
    parser.add_argument(
        "--campaign", type=Path, help="the campaign file (rows, reference numbers)"
    )
    parser.set_defaults(func=_report)


def _report(args: argparse.Namespace) -> int:
    # Imported here: `lucy --help` and the other subcommands start without it.
    from executive.campaign import RESULTS_FILE, load_campaign, write_report

    if not (args.dir / RESULTS_FILE).exists():
        raise InputError(
            f"{args.dir} has no {RESULTS_FILE}", fix="Give a campaign's --out directory"
        )
    spec = load_campaign(args.campaign) if args.campaign is not None else None
    print(f"report: {write_report(args.dir, spec)}")
    return 0
