"""``lucy run``: one task tree on one scene with one object, judged by the referee."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING

from common.errors import InputError
from executive.commands.arguments import (
    bounded_float,
    finite_triple,
    output_path,
    png_path,
    seed,
)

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
    parser.add_argument(
        "--seed", type=seed, default=0, help="trial seed, a whole number >= 0 (0)"
    )
    parser.add_argument(
        "--arg",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="a value for one of the tree's args (repeatable)",
    )
    parser.add_argument("--rrd", type=output_path, help="write a Rerun recording here")
    parser.add_argument(
        "--json", type=output_path, help="write the run's JSON result here"
    )
    parser.add_argument(
        "--png",
        type=png_path,
        help="write a picture of the end of the trial here (.png)",
    )
    parser.add_argument(
        "--budget",
        type=bounded_float(0.0, 3600.0, low_open=True),
        default=120.0,
        help="sim-time budget [s], in (0, 3600] (120)",
    )
    parser.add_argument(
        "--tick-rate",
        type=bounded_float(0.0, 1000.0, low_open=True),
        default=10.0,
        help="tree tick rate [Hz], in (0, 1000] (10)",
    )
    parser.add_argument(
        "--pose-offset",
        type=finite_triple,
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
    _check_tick_rate(request.scene, request.object, args.tick_rate)
    rig = build_rig(request.scene, request.object)
    # Every output is written even when another fails; the paths were checked
    # before the run, so a failure here is the disk's, and it is reported at once.
    failed: dict[str, str] = {}  # flag -> why
    try:
        record = run_trial(request, tree=tree, rig=rig)
        if args.png is not None:
            image = cv2.cvtColor(trial_views(rig.sim), cv2.COLOR_RGB2BGR)
            try:
                written = bool(cv2.imwrite(str(args.png), image))
            except cv2.error:
                written = False
            if not written:
                failed["--png"] = f"{args.png} (OpenCV could not write it)"
    finally:
        rig.sim.close()
    if args.json is not None:
        text = json.dumps(record.to_json(), indent=2) + "\n"
        try:
            args.json.write_text(text, encoding="utf-8")
        except OSError as exc:
            failed["--json"] = f"{args.json} ({exc.strerror or exc})"
    _print_summary(record, args, failed)
    if failed:
        what = "; ".join(f"{flag} {why}" for flag, why in failed.items())
        raise InputError(
            f"the trial ran, but could not write {what}",
            fix="The other outputs listed above were written",
        )
    return 0 if record.succeeded else 1


def _check_tick_rate(scene: str, obj: str, tick_rate_hz: float) -> None:
    """The tick period must be whole physics steps of the scene (before building it)."""
    from common.timing import whole_steps
    from world.scene import load_object_spec, load_scene_spec

    timestep_s = load_scene_spec(scene).physics.timestep_s
    load_object_spec(obj)  # an unknown object fails here too, before the build
    if whole_steps(1.0 / tick_rate_hz, timestep_s) is None:
        raise InputError(
            f"--tick-rate {tick_rate_hz:g} Hz gives a tick period of "
            f"{1.0 / tick_rate_hz:g} s, not a whole number of the scene's "
            f"{timestep_s:g} s physics steps",
            fix="Use a rate whose period is a multiple of the timestep, e.g. 10 or 20",
        )


def _print_summary(
    record: TrialRecord, args: argparse.Namespace, failed: dict[str, str]
) -> None:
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
    for what, option, path in (
        ("recording", "--rrd", args.rrd),
        ("result", "--json", args.json),
        ("picture", "--png", args.png),
    ):
        if path is not None and option not in failed:
            print(f"  {what}: {path}")
