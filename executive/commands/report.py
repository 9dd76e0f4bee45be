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
    parser.add_argument(
        "--against",
        type=Path,
        metavar="OTHER",
        help="another campaign directory on the same seeds: add the paired "
        "comparison (exact McNemar test on the discordant pairs)",
    )
    parser.set_defaults(func=_report)


def _report(args: argparse.Namespace) -> int:
    # Imported here: `lucy --help` and the other subcommands start without it.
    from executive.campaign import (
        RESULTS_FILE,
        compare_campaigns,
        load_campaign,
        read_results,
        results_file,
        write_report,
    )

    if results_file(args.dir) is None:
        raise InputError(
            f"{args.dir} has no {RESULTS_FILE}", fix="Give a campaign's --out directory"
        )
    if args.against is not None and results_file(args.against) is None:
        raise InputError(
            f"--against {args.against} has no {RESULTS_FILE}",
            fix="Give another campaign's --out directory",
        )
    spec = load_campaign(args.campaign) if args.campaign is not None else None
    report = write_report(args.dir, spec, against=args.against)
    if args.against is not None:
        here, other = results_file(args.dir), results_file(args.against)
        assert here is not None and other is not None  # checked above
        comparison = compare_campaigns(read_results(here), read_results(other))
        total = comparison.total
        print(
            f"paired: {total.pairs} trials; successes {total.successes_a} here, "
            f"{total.successes_b} in {args.against}; discordant {total.only_a} / "
            f"{total.only_b}; exact McNemar p = {total.mcnemar_p():.3g}"
        )
    print(f"report: {report}")
    return 0
