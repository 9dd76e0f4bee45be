"""``lucy run``: one task tree on one scene with one object, judged by the referee."""

from __future__ import annotations

import argparse
from pathlib import Path

from common.errors import InputError
from executive.commands.arguments import (
    bounded_float,
    bounded_int,
    finite_triple,
    input_file,
    seed,
)
from executive.commands.trial_output import add_output_flags, exit_code, run_and_report

__all__ = ("check_inputs", "register")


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
    add_output_flags(parser)
    parser.add_argument(
        "--library",
        type=input_file,
        help="a primitive library file of your own (default: "
        "configs/primitives/library.yaml), e.g. after lucy primitive learn",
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
        "--pose-offset-detections",
        type=bounded_int(0, 1000),
        default=0,
        metavar="N",
        help="fault injection: offset only the first N detections (0: all)",
    )
    faults = parser.add_mutually_exclusive_group()
    faults.add_argument(
        "--empty-table",
        action="store_true",
        help="fault injection: put the object out of sight",
    )
    faults.add_argument(
        "--object-y",
        type=bounded_float(-1.0, 1.0),
        default=None,
        metavar="Y",
        help="fault injection: put the object 0.15 m from the table edge at this "
        "sideways position [m], in [-1, 1] (e.g. outside the first view)",
    )
    parser.add_argument(
        "--pull",
        type=bounded_float(0.0, 200.0),
        default=0.0,
        metavar="N",
        help="fault injection: pull the object down with this force [N] for "
        "0.5 s (1 s with --slippery) once the robot retreats with it, in [0, 200]",
    )
    parser.add_argument(
        "--slippery",
        type=bounded_float(0.0, 1.0, low_open=True),
        default=1.0,
        metavar="F",
        help="fault injection: scale the object's friction by F while it is "
        "pulled (with --pull 0 too), in (0, 1]",
    )
    parser.add_argument(
        "--pull-delay",
        type=bounded_float(0.0, 60.0),
        default=0.0,
        metavar="S",
        help="fault injection: start the pull this long after the retreat "
        "starts [s], in [0, 60]",
    )
    parser.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    # The simulation stack is imported here, not at the top: `lucy --help` and the
    # other subcommands start without it.
    from executive.commands.tree import parse_arg
    from executive.trial import Faults, TrialRequest, load_trial_tree

    request = TrialRequest(
        task=args.task,
        scene=args.scene,
        object=args.object,
        seed=args.seed,
        args=TrialRequest.pairs(dict(parse_arg(a) for a in args.arg)),
        budget_s=args.budget,
        tick_rate_hz=args.tick_rate,
        rrd=args.rrd,
        faults=Faults(
            pose_offset_m=args.pose_offset,
            pose_offset_detections=args.pose_offset_detections,
            empty_table=args.empty_table,
            object_y_m=args.object_y,
            pull_N=args.pull,
            pull_delay_s=args.pull_delay,
            slippery=args.slippery,
        ),
        library=args.library,
    )
    # The tree is read once, and bad input fails before the (slower) simulation
    # is built; the rig is built for the scene and object the request names.
    tree = load_trial_tree(request)
    check_inputs(request.scene, request.object, args.tick_rate, args.library)
    record = run_and_report(request, tree, args)
    return exit_code(record, args.exit_from)


def check_inputs(
    scene: str, obj: str, tick_rate_hz: float, library: Path | None
) -> None:
    """Scene, object, library and tick rate, all before the (slower) build.

    Args:
        scene: scene name or file.
        obj: object id or file.
        tick_rate_hz: the tree's tick rate [Hz].
        library: a primitive library file, or ``None``.

    Raises:
        InputError: any of them is bad.
    """
    from common.timing import whole_steps
    from primitives import PrimitiveLibrary
    from world.scene import load_object_spec, load_scene_spec

    timestep_s = load_scene_spec(scene).physics.timestep_s
    load_object_spec(obj)
    if library is not None:
        PrimitiveLibrary.load(library)
    if whole_steps(1.0 / tick_rate_hz, timestep_s) is None:
        raise InputError(
            f"--tick-rate {tick_rate_hz:g} Hz gives a tick period of "
            f"{1.0 / tick_rate_hz:g} s, not a whole number of the scene's "
            f"{timestep_s:g} s physics steps",
            fix="Use a rate whose period is a multiple of the timestep, e.g. 10 or 20",
        )
