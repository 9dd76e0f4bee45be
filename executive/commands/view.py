"""``lucy view``: render one trial's start as a picture a person can look at."""

from __future__ import annotations

import argparse
from pathlib import Path

from common.errors import InputError
from executive.commands.arguments import bounded_int, png_path, seed

__all__ = ("register",)


def register(
    subparsers: argparse._SubParsersAction[argparse.ArgumentParser], help: str
) -> None:
    """Add the ``view`` subcommand.

    Args:
        subparsers: the ``lucy`` subparser collection.
        help: its one line in ``lucy --help`` (from :mod:`executive.cli`).
    """
    parser = subparsers.add_parser(
        "view",
        help=help,
        description=(
            "Build a scene with one object, reset it with a seed (object placed and "
            "settled, robot at its start pose) and write a PNG with the overview "
            "camera on the left and the robot's head camera on the right."
        ),
    )
    parser.add_argument(
        "--scene",
        default="dining_table",
        help="scene name or YAML path (configs/scenes)",
    )
    parser.add_argument(
        "--object", default="mug", help="object name or YAML path (configs/objects)"
    )
    parser.add_argument(
        "--seed", type=seed, default=0, help="trial seed (placement), >= 0"
    )
    parser.add_argument(
        "--out", type=png_path, default=Path("scene.png"), help="PNG file to write"
    )
    parser.add_argument(
        "--width",
        type=bounded_int(16, 640),
        default=640,
        help="width of each view [px], 16-640",
    )
    parser.add_argument(
        "--height",
        type=bounded_int(16, 480),
        default=480,
        help="height of each view [px], 16-480",
    )
    parser.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    # Imported here: `lucy --help` and the other subcommands start without them.
    import cv2

    from world import Sim
    from world.views import trial_views

    if not 16 <= args.width <= 640 or not 16 <= args.height <= 480:
        raise InputError(
            f"view size {args.width}x{args.height} is outside 16x16 to 640x480",
            fix="Pass --width <= 640 and --height <= 480",
        )
    with Sim.load(args.scene, args.object) as sim:
        info = sim.reset(args.seed)
        image = trial_views(sim, width=args.width, height=args.height)
    out: Path = args.out
    if out.parent and not out.parent.exists():
        raise InputError(
            f"directory {out.parent} does not exist", fix="Create it first"
        )
    if not cv2.imwrite(str(out), cv2.cvtColor(image, cv2.COLOR_RGB2BGR)):
        raise InputError(f"could not write {out}", fix="Use a .png path you can write")
    p = info.placement
    print(
        f"wrote {out} ({image.shape[1]}x{image.shape[0]}): {args.object} on "
        f"{args.scene}, seed {args.seed}, {p.x_from_near_edge_m:.3f} m from the edge, "
        f"y {p.y_m:+.3f} m"
    )
    return 0
