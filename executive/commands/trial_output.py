"""What ``lucy run`` and ``lucy replay`` share: output flags, the run, the summary.

Both run one trial on a freshly built rig and write what the user asked for
(``--json``, ``--rrd``, ``--png``, ``--mp4``), print the robot's and the referee's
verdicts (and one line when they disagree), and pick the exit code from the
referee (default) or the robot (``--exit-from robot``).
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import TYPE_CHECKING, Any

from common.errors import InputError
from executive.commands.arguments import output_path, png_path

if TYPE_CHECKING:
    from executive.runner import RunResult, RunStart, TickRecord
    from executive.trees.spec import TreeSpec
    from executive.trial.record import TrialRecord
    from executive.trial.request import TrialRequest

__all__ = ("add_output_flags", "exit_code", "run_and_report")

#: Who decides the exit code (``--exit-from``): the referee judges with ground
#: truth, as the paper did; the robot reports what it sensed.
EXIT_FROM = ("referee", "robot")


def add_output_flags(parser: argparse.ArgumentParser) -> None:
    """Add ``--rrd``, ``--json``, ``--png``, ``--mp4``, ``--exit-from``.

    Args:
        parser: the subcommand's parser.
    """
    parser.add_argument("--rrd", type=output_path, help="write a Rerun recording here")
    parser.add_argument(
        "--json", type=output_path, help="write the run's JSON record here"
    )
    parser.add_argument(
        "--png",
        type=png_path,
        help="write a picture of the end of the trial here (.png)",
    )
    parser.add_argument(
        "--mp4",
        type=mp4_path,
        help="write a video of the trial here (.mp4): an overview camera following "
        "the robot, with sim time, the running node and the verdict",
    )
    parser.add_argument(
        "--exit-from",
        choices=EXIT_FROM,
        default="referee",
        help="whose verdict decides the exit code: the referee's (ground truth, "
        "the default) or the robot's own",
    )
    parser.add_argument(
        "--no-progress", action="store_true", help="no progress bar on stderr"
    )


def mp4_path(text: str) -> Any:
    """A flag type: an MP4 file Lucy will write (``.mp4``, folder writable).

    Args:
        text: the flag's value.
    """
    path = output_path(text)
    if path.suffix.lower() != ".mp4":
        raise argparse.ArgumentTypeError(f"{text!r} does not end in .mp4")
    return path


class _Progress:
    """A progress bar over the trial's sim-time budget (a run observer).

    The bar appears when the run starts, after the tree's nodes were set up: a
    setup error (an unknown approach, a malformed file) is then the only line on
    stderr.
    """

    def __init__(self, budget_s: float, *, enabled: bool) -> None:
        self._budget_s = budget_s
        self._enabled = enabled
        self._bar: Any = None
        self._start = 0.0

    def on_start(self, start: RunStart) -> None:
        from tqdm import tqdm

        self._start = start.sim_time_s
        self._bar = tqdm(
            total=round(self._budget_s, 1),
            unit="sim s",
            desc="trial",
            disable=not self._enabled,
            file=sys.stderr,
            dynamic_ncols=True,
            mininterval=1.0,  # at most a line a second where stderr is a file
            bar_format="{desc}: {n:.1f} / {total:.0f} sim s {bar} {postfix}",
        )

    def on_tick(self, record: TickRecord) -> None:
        if self._bar is None:
            return
        if record.tip is not None:
            self._bar.set_postfix_str(record.tip.rsplit("/", 1)[-1], refresh=False)
        now = round(record.sim_time_s - self._start, 1)
        self._bar.update(now - self._bar.n)

    def on_finish(self, result: RunResult) -> None:
        del result
        if self._bar is not None:
            self._bar.close()


def run_and_report(
    request: TrialRequest, tree: TreeSpec, args: argparse.Namespace
) -> TrialRecord:
    """Run the trial on a new rig, write the outputs, print the verdicts.

    Every output is written even when another fails; the paths were checked when
    the flags were parsed, so a failure here is the disk's, and it is reported as
    one line naming what was and was not written.

    Args:
        request: the trial (its ``rrd`` set from ``--rrd``).
        tree: the request's validated tree.
        args: the parsed flags (``--json``, ``--png``, ``--mp4``, ...).

    Returns:
        The record.

    Raises:
        InputError: an output could not be written (after the run).
    """
    import cv2

    from executive.trial import build_rig, run_trial
    from world.views import trial_views

    library = None if request.library is None else str(request.library)
    rig = build_rig(request.scene, request.object, library)
    failed: dict[str, str] = {}  # flag -> why
    watchers: list[Any] = [_Progress(request.budget_s, enabled=not args.no_progress)]
    video = None
    if args.mp4 is not None:
        from executive.recording.video import TrialVideo

        video = TrialVideo(args.mp4, rig.sim, fps=request.tick_rate_hz)
        watchers.append(video)
    try:
        record = run_trial(request, tree=tree, rig=rig, observers=watchers)
        if video is not None:
            try:
                video.finish(record)
            except OSError as exc:
                failed["--mp4"] = f"{args.mp4} ({exc})"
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
    print_summary(record, args, failed)
    if failed:
        what = "; ".join(f"{flag} {why}" for flag, why in failed.items())
        raise InputError(
            f"the trial ran, but could not write {what}",
            fix="The other outputs listed above were written",
        )
    return record


def print_summary(
    record: TrialRecord, args: argparse.Namespace, failed: dict[str, str]
) -> None:
    """Print the trial, the robot's and the referee's verdicts and the outputs.

    Args:
        record: the trial's record.
        args: the parsed flags (which outputs were asked for).
        failed: outputs that could not be written (left out of the list).
    """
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
    if record.succeeded != referee.success:
        robot = "success" if record.succeeded else "failure"
        print(
            f"  DISAGREE: the robot reported {robot}, the referee judged {verdict}; "
            f"the exit code follows the {args.exit_from} (--exit-from)"
        )
    for what, option, path in (
        ("recording", "--rrd", args.rrd),
        ("result", "--json", args.json),
        ("picture", "--png", args.png),
        ("video", "--mp4", args.mp4),
    ):
        if path is not None and option not in failed:
            print(f"  {what}: {path}")


def exit_code(record: TrialRecord, exit_from: str) -> int:
    """0 when the chosen verdict is success, else 1.

    Args:
        record: the trial's record.
        exit_from: ``referee`` or ``robot``.
    """
    succeeded = record.referee.success if exit_from == "referee" else record.succeeded
    return 0 if succeeded else 1
