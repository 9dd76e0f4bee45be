"""``lucy doctor``: check that this machine can simulate and render headless."""

from __future__ import annotations

import argparse

from world.environment import check_environment

__all__ = ("register",)


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``doctor`` subcommand.

    Args:
        subparsers: the ``lucy`` subparser collection.
    """
    parser = subparsers.add_parser(
        "doctor",
        help="check MuJoCo, Pinocchio and headless rendering on this machine",
        description="Print library versions and render one frame offscreen.",
    )
    parser.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    report = check_environment()
    print(f"mujoco     {report.mujoco_version}")
    print(f"pinocchio  {report.pinocchio_version}")
    print(f"MUJOCO_GL  {report.gl_backend}")
    if report.render_ok:
        print("rendering  ok (offscreen frame rendered)")
        return 0
    print(f"rendering  FAILED: {report.render_error}")
    print("hint: install libEGL (Debian: libegl1) or set MUJOCO_GL=osmesa")
    return 1
