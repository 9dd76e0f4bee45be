"""``lucy view``: render one trial's start as a picture a person can look at."""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import TYPE_CHECKING

from common.errors import InputError
from executive.commands.arguments import bounded_int, output_path, png_path, seed

if TYPE_CHECKING:
    from world import Sim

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
            "camera on the left and the robot's head camera on the right (--out, "
            "scene.png when nothing else is asked), the composed scene as MJCF "
            "that plain MuJoCo loads (--mjcf), or open MuJoCo's viewer on it "
            "(--interactive, where a display exists)."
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
    parser.add_argument("--out", type=png_path, help="PNG file to write")
    parser.add_argument(
        "--mjcf",
        type=output_path,
        help="write the composed scene as MJCF here, with the reset state as the "
        "keyframe 'trial_start'",
    )
    parser.add_argument(
        "--interactive",
        action="store_true",
        help="open MuJoCo's passive viewer on the reset scene (needs a display)",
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
    from world.scene import scene_mjcf
    from world.views import trial_views

    if args.interactive and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    ):
        raise InputError(
            "--interactive needs a display, and this machine has none (DISPLAY and "
            "WAYLAND_DISPLAY are unset)",
            fix="Write a picture with --out or the scene with --mjcf instead",
        )
    out: Path | None = args.out
    if out is None and args.mjcf is None and not args.interactive:
        out = Path("scene.png")
    with Sim.load(args.scene, args.object) as sim:
        info = sim.reset(args.seed)
        p = info.placement
        where = (
            f"{args.object} on {args.scene}, seed {args.seed}, "
            f"{p.x_from_near_edge_m:.3f} m from the edge, y {p.y_m:+.3f} m"
        )
        if args.mjcf is not None:
            scene = sim.scene
            xml = scene_mjcf(scene.scene, scene.obj, scene.robot, qpos=sim.data.qpos)
            try:
                args.mjcf.write_text(xml, encoding="utf-8")
            except OSError as exc:
                raise InputError(f"could not write {args.mjcf}: {exc}") from None
            print(f"wrote {args.mjcf}: MJCF of {where} (keyframe 'trial_start')")
        if out is not None:
            image = trial_views(sim, width=args.width, height=args.height)
            if not cv2.imwrite(str(out), cv2.cvtColor(image, cv2.COLOR_RGB2BGR)):
                raise InputError(
                    f"could not write {out}", fix="Use a .png path you can write"
                )
            print(f"wrote {out} ({image.shape[1]}x{image.shape[0]}): {where}")
        if args.interactive:
            _show(sim)
    return 0


def _show(sim: Sim) -> None:
    """MuJoCo's passive viewer on the reset state, until its window closes."""
    import time

    import mujoco.viewer

    with mujoco.viewer.launch_passive(sim.model, sim.data) as viewer:
        while viewer.is_running():
            viewer.sync()
            time.sleep(1.0 / 30.0)
