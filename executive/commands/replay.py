"""``lucy replay``: run one campaign trial again from its record, and check it.

The record holds everything that defines the trial (task, scene, object, seed, the
tree's arguments, budget, tick rate, faults, library), so the trial runs again
exactly; the new record must equal the stored one apart from wall times, and the
command says whether it does. A record written by another Lucy version or commit
replays with a warning naming both.
"""

from __future__ import annotations

import argparse
import difflib
import sys
from pathlib import Path

from common.errors import InputError
from executive.commands.trial_output import add_output_flags, run_and_report

__all__ = ("register",)


def register(
    subparsers: argparse._SubParsersAction[argparse.ArgumentParser], help: str
) -> None:
    """Add the ``replay`` subcommand.

    Args:
        subparsers: the ``lucy`` subparser collection.
        help: its one line in ``lucy --help`` (from :mod:`executive.cli`).
    """
    parser = subparsers.add_parser(
        "replay",
        help=help,
        description=(
            "Run one trial of a campaign again from its record in "
            "DIR/trials.jsonl (or trials.jsonl.gz), with the outputs asked for, and "
            "check that the new record equals the stored one (wall times aside). "
            "Exit 0 when it does, 1 when it differs, 2 on bad input."
        ),
    )
    parser.add_argument("dir", type=Path, help="the campaign's output directory")
    parser.add_argument(
        "trial_id", help="the trial's id, e.g. dining_table/noodle_box/03"
    )
    add_output_flags(parser)
    parser.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    from common.version import __version__, source_commit
    from executive.campaign import read_results, results_file
    from executive.commands.run import check_inputs
    from executive.trial import TrialError, load_trial_tree

    path = results_file(args.dir)
    if path is None:
        raise InputError(
            f"{args.dir} has no trials.jsonl", fix="Give a campaign's --out directory"
        )
    records = {r.trial_id: r for r in read_results(path)}
    record = records.get(args.trial_id)
    if record is None:
        close = difflib.get_close_matches(args.trial_id, list(records), n=3)
        raise InputError(
            f"{path} holds no trial {args.trial_id!r}",
            source=path,
            choices=close,
            fix="Give a trial id from the campaign (its report lists the failed "
            "ones with their replay commands)",
        )
    if isinstance(record, TrialError):
        raise InputError(
            f"trial {args.trial_id!r} ended with an error ({record.error_type}: "
            f"{record.message}); it has no record to replay",
            source=path,
            fix="Run the campaign again to retry it",
        )
    written = record.provenance
    if (written.lucy_version, written.commit) != (__version__, source_commit()):
        print(
            f"lucy: warning: the record was written by lucy {written.lucy_version} "
            f"at commit {written.commit}; this is lucy {__version__} at commit "
            f"{source_commit()}: results may differ",
            file=sys.stderr,
        )
    request = record.request(rrd=args.rrd)
    tree = load_trial_tree(request)
    check_inputs(request.scene, request.object, request.tick_rate_hz, request.library)
    again = run_and_report(request, tree, args)
    old, new = record.comparable(), again.comparable()
    if old == new:
        print(f"replay: the record of {args.trial_id} is reproduced exactly")
        return 0
    keys = sorted(k for k in old.keys() | new.keys() if old.get(k) != new.get(k))
    print(f"replay: DIFFERS from the stored record of {args.trial_id} in {keys}")
    return 1
