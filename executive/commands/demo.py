"""``lucy demo``: record a demonstration by tracking the demonstrator's marker board."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from common.paths import REPO_ROOT
from executive.commands.arguments import output_path

__all__ = ("register",)


def register(
    subparsers: argparse._SubParsersAction[argparse.ArgumentParser], help: str
) -> None:
    """Add the ``demo`` subcommand and its ``record`` verb.

    Args:
        subparsers: the ``lucy`` subparser collection.
        help: its one line in ``lucy --help`` (from :mod:`executive.cli`).
    """
    parser = subparsers.add_parser(
        "demo",
        help=help,
        description=(
            "Demonstrations by observation (paper section 3.3): a demonstrator moves "
            "an ArUco board along a path in front of the robot's head camera; the "
            "recorder tracks it and writes t,x,y,z,roll,pitch,yaw. See "
            "docs/demonstrations.md."
        ),
    )
    verbs = parser.add_subparsers(title="verbs", metavar="VERB")
    verbs.required = True
    record = verbs.add_parser(
        "record",
        help="record a demonstration file (configs/demos/*.yaml) into a CSV",
        description=(
            "Simulate the demonstration, track the board at the file's rate_hz, and "
            "write the grasp frame's path in base_footprint as CSV "
            "(t,x,y,z,roll,pitch,yaw; extrinsic x-y-z Euler angles in radians). "
            "Frames without the board are skipped and counted. Learn a primitive "
            "from it with `lucy primitive learn DEMO.csv --out P.yaml`."
        ),
    )
    record.add_argument("spec", type=Path, metavar="DEMO.yaml")
    record.add_argument("--out", type=output_path, required=True, metavar="DEMO.csv")
    record.add_argument(
        "--truth",
        type=output_path,
        default=None,
        metavar="TRUE.csv",
        help="also write the demonstrator's true path (simulator ground truth) at "
        "the same instants, for comparison",
    )
    record.add_argument(
        "--no-progress", action="store_true", help="no progress bar on stderr"
    )
    record.set_defaults(func=_record)


def _record(args: argparse.Namespace) -> int:
    # Imported here: `lucy --help` and the other subcommands start without them.
    from tqdm import tqdm

    from world.demonstrator import (
        load_demo_spec,
        record_demonstration,
        write_demonstration_csv,
    )

    spec = load_demo_spec(args.spec)
    with tqdm(
        desc="recording",
        unit="frame",
        file=sys.stderr,
        disable=args.no_progress,
        mininterval=1.0,
        dynamic_ncols=True,
    ) as bar:

        def advance(done: int, total: int) -> None:
            bar.total = total
            bar.update(done - bar.n)

        recording = record_demonstration(spec, progress=advance)
    source = _portable(args.spec)
    path = write_demonstration_csv(recording, args.out, demo_file=source)
    print(
        f"wrote {path}: {recording.t_s.size} samples from {recording.n_frames} frames "
        f"at {spec.rate_hz:g} Hz, {recording.n_skipped} skipped (no board)"
    )
    if recording.t_s.size:
        print(
            "against the demonstrator's true path: position RMS "
            f"{1000 * recording.position_rms_m():.2f} mm, orientation RMS "
            f"{recording.orientation_rms_deg():.3f} deg"
        )
    if args.truth is not None:
        truth = write_demonstration_csv(
            recording, args.truth, demo_file=source, true_path=True
        )
        print(f"wrote {truth}: the true path at the same instants")
    return 0 if recording.t_s.size else 1


def _portable(path: Path) -> str:
    """The path relative to the checkout when it lies inside it."""
    try:
        return path.resolve().relative_to(REPO_ROOT).as_posix()
    except ValueError:
        return str(path)
