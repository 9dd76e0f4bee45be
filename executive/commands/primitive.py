"""``lucy primitive``: learn a DMP from demonstrations, roll it out, plot it."""

from __future__ import annotations

import argparse
import datetime
import math
from collections.abc import Sequence
from pathlib import Path
from typing import get_args

import numpy as np
from numpy.typing import NDArray

from common.errors import InputError
from common.paths import REPO_ROOT
from common.version import __version__
from executive.commands.arguments import bounded_float, bounded_int, output_path
from primitives import (
    DEFAULT_ALPHA_X,
    DEFAULT_FRAME,
    DEFAULT_N_BASIS,
    DMP,
    FORMULATIONS,
    PAPER_ALPHA_X,
    REGRESSIONS,
    Demonstration,
    LearningOptions,
    Provenance,
    Trajectory,
    WidthRule,
    load_demonstration,
    load_primitive,
    save_primitive,
    write_trajectory_csv,
)

__all__ = ("register",)


def register(
    subparsers: argparse._SubParsersAction[argparse.ArgumentParser], help: str
) -> None:
    """Add the ``primitive`` subcommand and its ``learn``, ``rollout``, ``plot``.

    Args:
        subparsers: the ``lucy`` subparser collection.
        help: its one line in ``lucy --help`` (from :mod:`executive.cli`).
    """
    parser = subparsers.add_parser(
        "primitive",
        help=help,
        description=(
            "Movement primitives: learn a DMP from demonstration CSV files "
            "(header t,x,y,z,roll,pitch,yaw), compute its motion, plot it. "
            "See docs/primitives.md."
        ),
    )
    verbs = parser.add_subparsers(title="verbs", metavar="VERB")
    verbs.required = True

    learn = verbs.add_parser(
        "learn",
        help="learn a primitive file from one or more demonstration CSV files",
        description=(
            "Learn a DMP from demonstrations (CSV: t,<dims>; several files are "
            "learned together) and write its primitive YAML file."
        ),
    )
    learn.add_argument("demos", nargs="+", type=Path, metavar="DEMO.csv")
    learn.add_argument("--out", type=output_path, required=True, metavar="P.yaml")
    learn.add_argument(
        "--basis",
        type=bounded_int(2, 1000),
        default=DEFAULT_N_BASIS,
        metavar="N",
        help=f"basis functions per dimension (default {DEFAULT_N_BASIS})",
    )
    learn.add_argument(
        "--formulation",
        choices=FORMULATIONS,
        default="hoffmann",
        help="hoffmann keeps the shape for any start/goal (default); ijspeert is "
        "the paper's eq. 6",
    )
    learn.add_argument(
        "--regression",
        choices=REGRESSIONS,
        default="ridge",
        help="ridge over all bases (default) or per-basis lwr (the paper's)",
    )
    learn.add_argument(
        "--alpha-x",
        type=bounded_float(1e-3, 100.0),
        default=DEFAULT_ALPHA_X,
        metavar="A",
        help=f"phase decay rate (default ln 100 = {DEFAULT_ALPHA_X:.3f}: the phase "
        f"ends at 0.01; the paper's code used {PAPER_ALPHA_X:g})",
    )
    learn.add_argument(
        "--widths",
        choices=get_args(WidthRule),
        default="overlap",
        help="basis widths: half-height at the neighbours' centres (default) or "
        "the paper's N^1.5 / (c_i alpha_x)",
    )
    learn.add_argument(
        "--samples",
        type=bounded_int(2, 100_000),
        default=None,
        metavar="N",
        help="resample each demonstration to N points before fitting (default: "
        "as recorded; the paper used 100)",
    )
    learn.add_argument(
        "--frame",
        default=None,
        help=f"frame of the samples (default: the CSV's '# frame:' or {DEFAULT_FRAME})",
    )
    learn.add_argument(
        "--dims",
        default=None,
        metavar="D,D,...",
        help="learn only these columns (default: all after t)",
    )
    learn.add_argument(
        "--note", default=None, help="provenance note (default: the CSV's description)"
    )
    learn.set_defaults(func=_learn)

    rollout = verbs.add_parser(
        "rollout",
        help="compute a primitive's motion and write it as CSV",
        description=(
            "Roll a primitive out from START to GOAL over DURATION and write rows "
            "t,<dims>. Negative values need '=': --start=-0.1,0.2,0.8"
        ),
    )
    rollout.add_argument("primitive", type=Path, metavar="P.yaml")
    rollout.add_argument("--out", type=output_path, required=True, metavar="TRAJ.csv")
    rollout.add_argument("--start", default=None, metavar="V,V,...")
    rollout.add_argument("--goal", default=None, metavar="V,V,...")
    rollout.add_argument(
        "--duration",
        type=bounded_float(0.0, 1e4, low_open=True),
        default=None,
        metavar="S",
    )
    rollout.add_argument(
        "--dt",
        type=bounded_float(0.0, 10.0, low_open=True),
        default=None,
        metavar="S",
    )
    rollout.set_defaults(func=_rollout)

    plot = verbs.add_parser(
        "plot",
        help="plot the demonstrations against the primitive's reproduction",
        description=(
            "Plot each dimension of the demonstrations (from the primitive's "
            "provenance, or --demo) against the primitive rolled out from the same "
            "start to the same goal over the same duration."
        ),
    )
    plot.add_argument("primitive", type=Path, metavar="P.yaml")
    plot.add_argument("--out", type=output_path, required=True, metavar="FIG.png")
    plot.add_argument(
        "--demo",
        type=Path,
        action="append",
        default=None,
        metavar="DEMO.csv",
        help="demonstration(s) to plot (default: those in the provenance)",
    )
    plot.set_defaults(func=_plot)


def _learn(args: argparse.Namespace) -> int:
    dims = _names(args.dims) if args.dims else None
    demos = [load_demonstration(p, dims=dims) for p in args.demos]
    first = demos[0]
    for demo in demos[1:]:
        if demo.dims != first.dims:
            raise InputError(
                f"columns {','.join(demo.dims)} differ from {first.source}'s "
                f"{','.join(first.dims)}",
                source=demo.source,
                line=1,
                fix="Learn demonstrations with the same columns together "
                "(or pick columns with --dims)",
            )
    frames = {d.metadata["frame"] for d in demos if "frame" in d.metadata}
    if args.frame is None and len(frames) > 1:
        raise InputError(
            f"the demonstrations are in different frames: {', '.join(sorted(frames))}",
            source=first.source,
            fix="Record them in one frame or pass --frame",
        )
    frame = args.frame or (frames.pop() if frames else DEFAULT_FRAME)
    if args.basis < 2:
        raise InputError(f"--basis must be at least 2, got {args.basis}")
    note = args.note
    if note is None:
        note = " | ".join(
            d.metadata["description"] for d in demos if "description" in d.metadata
        )
    provenance = Provenance(
        demonstrations=tuple(_portable(Path(d.source or "")) for d in demos),
        learned_at=datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        lucy_version=__version__,
        synthetic=any(d.synthetic for d in demos),
        note=note,
    )
    dmp = DMP.learn(
        [d.t for d in demos],
        [d.y for d in demos],
        n_basis=args.basis,
        formulation=args.formulation,
        dims=first.dims,
        frame=frame,
        alpha_x=args.alpha_x,
        width_rule=args.widths,
        learning=LearningOptions(regression=args.regression, n_samples=args.samples),
        provenance=provenance,
    )
    path = save_primitive(dmp, args.out)
    rmse = _reproduction_rmse(dmp, demos)
    print(
        f"wrote {path}: {dmp.formulation}, {dmp.n_basis} basis functions, "
        f"dims {dmp.dims}"
    )
    print(
        "reproduction RMSE: "
        + ", ".join(f"{d} {e:.2e}" for d, e in zip(dmp.dims, rmse, strict=True))
    )
    if provenance.synthetic:
        print("note: the demonstrations are marked synthetic; so is the primitive")
    return 0


def _rollout(args: argparse.Namespace) -> int:
    dmp = load_primitive(args.primitive)
    start = _vector(args.start, dmp, "--start")
    goal = _vector(args.goal, dmp, "--goal")
    for flag, value in (("--duration", args.duration), ("--dt", args.dt)):
        if value is not None and not (math.isfinite(value) and value > 0.0):
            raise InputError(
                f"{flag} must be a positive number of seconds, got {value}"
            )
    trajectory = dmp.rollout(start=start, goal=goal, duration=args.duration, dt=args.dt)
    path = write_trajectory_csv(
        trajectory,
        args.out,
        metadata={"primitive": str(args.primitive), "frame": dmp.frame},
    )
    print(f"wrote {path}: {trajectory.n_steps} rows, {trajectory.duration_s:.3f} s")
    return 0


def _plot(args: argparse.Namespace) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    dmp = load_primitive(args.primitive)
    paths = (
        args.demo
        if args.demo
        else [_resolve(p, args.primitive) for p in _provenance_demos(dmp)]
    )
    if not paths:
        raise InputError(
            "the primitive names no demonstration to plot against",
            source=args.primitive,
            fix="Pass --demo DEMO.csv",
        )
    demos = [load_demonstration(p, dims=dmp.dims) for p in paths]
    figure, axes = plt.subplots(
        dmp.n_dims, 1, sharex=True, figsize=(7.0, 1.8 * dmp.n_dims), squeeze=False
    )
    for index, demo in enumerate(demos):
        reproduction = _reproduce(dmp, demo, alone=len(demos) == 1)
        for d, axis in enumerate(axes[:, 0]):
            axis.plot(
                demo.t - demo.t[0],
                demo.y[:, d],
                ".",
                ms=2.5,
                color="0.55",
                label="demonstration" if index == 0 else None,
            )
            axis.plot(
                reproduction.t,
                reproduction.y[:, d],
                "-",
                lw=1.2,
                color="C0",
                label="primitive" if index == 0 else None,
            )
            axis.set_ylabel(f"{dmp.dims[d]} {_unit(dmp.dims[d])}".strip())
    axes[0, 0].legend(loc="best", fontsize="small")
    axes[-1, 0].set_xlabel("t [s]")
    synthetic = (
        " (synthetic demonstration)"
        if dmp.provenance and dmp.provenance.synthetic
        else ""
    )
    figure.suptitle(
        f"{args.primitive.name}: {dmp.formulation}, {dmp.n_basis} basis "
        f"functions{synthetic}",
        fontsize="medium",
    )
    figure.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(args.out, dpi=120)
    plt.close(figure)
    print(f"wrote {args.out}")
    return 0


#: Units of the demonstration dimensions (docs/demonstrations.md): positions in
#: metres, orientations in radians (extrinsic x-y-z angles).
_UNITS = {
    "x": "[m]",
    "y": "[m]",
    "z": "[m]",
    "roll": "[rad]",
    "pitch": "[rad]",
    "yaw": "[rad]",
}


def _unit(dim: str) -> str:
    return _UNITS.get(dim, "")


def _reproduce(
    dmp: DMP, demo: Demonstration, *, alone: bool, n_steps: int = 1000
) -> Trajectory:
    """Roll ``dmp`` out over ``demo``'s duration, from its start to its goal.

    A primitive learned from this demonstration ``alone`` starts and ends where the
    smoothed demonstration does; otherwise the demonstration's first and last
    samples are used.
    """
    duration = float(demo.t[-1] - demo.t[0])
    return dmp.rollout(
        start=dmp.start if alone else demo.y[0],
        goal=dmp.goal if alone else demo.y[-1],
        duration=duration,
        dt=duration / n_steps,
    )


def _reproduction_rmse(dmp: DMP, demos: Sequence[Demonstration]) -> list[float]:
    errors = []
    for demo in demos:
        trajectory = _reproduce(dmp, demo, alone=len(demos) == 1, n_steps=2000)
        times = demo.t - demo.t[0]
        planned = np.stack(
            [
                np.interp(times, trajectory.t, trajectory.y[:, d])
                for d in range(dmp.n_dims)
            ],
            axis=1,
        )
        errors.append(np.sqrt(np.mean((planned - demo.y) ** 2, axis=0)))
    return [float(e) for e in np.sqrt(np.mean(np.square(errors), axis=0))]


def _provenance_demos(dmp: DMP) -> tuple[str, ...]:
    return dmp.provenance.demonstrations if dmp.provenance is not None else ()


def _resolve(name: str, primitive: Path) -> Path:
    path = Path(name)
    for candidate in (path, REPO_ROOT / path):
        if candidate.is_file():
            return candidate
    raise InputError(
        f"demonstration {name!r} named in the provenance is not found",
        source=primitive,
        fix="Pass --demo DEMO.csv",
    )


def _portable(path: Path) -> str:
    """The path relative to the checkout when it lies inside it."""
    resolved = path.resolve()
    try:
        return resolved.relative_to(REPO_ROOT).as_posix()
    except ValueError:
        return str(path)


def _names(text: str) -> tuple[str, ...]:
    names = tuple(n.strip() for n in text.split(","))
    if not all(names):
        raise InputError(
            f"--dims {text!r} has an empty name", fix="Write names separated by commas"
        )
    return names


def _vector(text: str | None, dmp: DMP, flag: str) -> NDArray[np.float64] | None:
    if text is None:
        return None
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise InputError(
            f"{flag} {text!r} is not a list of numbers",
            fix=f"Write {dmp.n_dims} numbers separated by commas, e.g. "
            f"{flag}={','.join(['0.0'] * dmp.n_dims)}",
        ) from None
    if len(values) != dmp.n_dims or not all(math.isfinite(v) for v in values):
        raise InputError(
            f"{flag} has {len(values)} value(s); the primitive has {dmp.n_dims} dims",
            choices=dmp.dims,
            fix="Give one finite value per dimension, in the order "
            + ",".join(dmp.dims),
        )
    return np.array(values)
