"""``lucy run``: one task tree on one scene with one object, judged by the referee."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING

from common.errors import InputError

if TYPE_CHECKING:
    from executive.trial.record import TrialRecord

__all__ = ("register",)


def register(
    subparsers: argparse._SubParsersAction[argparse.ArgumentParser], help: str
) -> None:
    """Add the ``run`` subcommand.

    Args:
        subparsers: the ``lucy`` subparser collection.
        help: its one line in ``lucy --help`` (from :mod:`executive.cli`).
    """
    parser = subparsers.add_parser(
        "run",
        help=help,
        description=(
            "Reset the scene with the seed, tick the task tree in lockstep with the "
            "simulation until it succeeds or fails, then let the referee judge the "
            "trial with ground truth. Exit 0 when the task succeeded, 1 when it "
            "failed, 2 on bad input."
        ),
    )
    parser.add_argument("task", type=Path, help="the task tree YAML file")
    parser.add_argument("--scene", required=True, help="scene name or YAML path")
    parser.add_argument("--object", required=True, help="object id or YAML path")
    parser.add_argument("--seed", type=int, default=0, help="trial seed (default 0)")
    parser.add_argument(
        "--arg",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="a value for one of the tree's args (repeatable)",
    )
    parser.add_argument("--rrd", type=Path, help="write a Rerun recording here")
    parser.add_argument("--json", type=Path, help="write the run's JSON result here")
    parser.add_argument(
        "--png", type=Path, help="write a picture of the end of the trial here"
    )
    parser.add_argument(
        "--budget", type=float, default=120.0, help="sim-time budget [s] (120)"
    )
    parser.add_argument(
        "--tick-rate", type=float, default=10.0, help="tree tick rate [Hz] (10)"
    )
    parser.add_argument(
        "--pose-offset",
        type=_triple,
        default=(0.0, 0.0, 0.0),
        metavar="DX,DY,DZ",
        help="fault injection: add this to every detected position [m]",
    )
    parser.add_argument(
        "--empty-table",
        action="store_true",
        help="fault injection: put the object out of sight",
    )
    parser.set_defaults(func=_run)


def _triple(text: str) -> tuple[float, float, float]:
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        values = ()
    if len(values) != 3:
        raise argparse.ArgumentTypeError(f"expected DX,DY,DZ in metres, got {text!r}")
    return (values[0], values[1], values[2])


def _check_writable(path: Path | None, flag: str) -> None:
    if path is not None and not path.parent.exists():
        raise InputError(
            f"{flag}: directory {path.parent} does not exist", fix="Create it first"
        )


def _run(args: argparse.Namespace) -> int:
    # The simulation stack is imported here, not at the top: `lucy --help` and the
    # other subcommands start without it.
    import cv2

    from executive.commands.tree import parse_arg
    from executive.trial import (
        Faults,
        TrialRequest,
        build_rig,
        load_trial_tree,
        run_trial,
    )
    from world.views import trial_views

    for path, flag in ((args.rrd, "--rrd"), (args.json, "--json"), (args.png, "--png")):
        _check_writable(path, flag)
    if args.budget <= 0 or args.tick_rate <= 0:
        raise InputError("--budget and --tick-rate must be positive")
    request = TrialRequest(
        task=args.task,
        scene=args.scene,
        object=args.object,
        seed=args.seed,
        args=TrialRequest.pairs(dict(parse_arg(a) for a in args.arg)),
        budget_s=args.budget,
        tick_rate_hz=args.tick_rate,
        rrd=args.rrd,
        faults=Faults(pose_offset_m=args.pose_offset, empty_table=args.empty_table),
    )
    # The tree is read once, and bad input fails before the (slower) simulation
    # is built; the rig is built for the scene and object the request names.
    tree = load_trial_tree(request)
    rig = build_rig(request.scene, request.object)
    try:
        record = run_trial(request, tree=tree, rig=rig)
        if args.png is not None:
            image = trial_views(rig.sim)
            if not cv2.imwrite(str(args.png), cv2.cvtColor(image, cv2.COLOR_RGB2BGR)):
                raise InputError(f"could not write {args.png}")
    finally:
        rig.sim.close()
    if args.json is not None:
        text = json.dumps(record.to_json(), indent=2) + "\n"
        args.json.write_text(text, encoding="utf-8")
    _print_summary(record, args)
    return 0 if record.succeeded else 1


def _print_summary(record: TrialRecord, args: argparse.Namespace) -> None:
    failure = record.failure
    referee = record.referee
    print(
        f"{record.tree} on {record.scene} with {record.object} "
        f"(seed {record.seed}): {record.status.upper()} after "
        f"{record.sim_time_s} s of sim time ({record.wall_time_s} s wall)"
    )
    if failure is not None:
        print(f"  robot: {failure.reason.value} at {failure.node}: {failure.message}")
    verdict = "success" if referee.success else f"failure ({referee.reason})"
    print(
        f"  referee: {verdict}; held at end {referee.held_at_end}, max table "
        f"force {referee.max_table_force_N} N, "
        f"base travel {record.base_travel_m} m"
    )
    for flag, path in (
        ("recording", args.rrd),
        ("result", args.json),
        ("picture", args.png),
    ):
        if path is not None:
            print(f"  {flag}: {path}")
