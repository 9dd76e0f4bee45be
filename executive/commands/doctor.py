"""``lucy doctor``: check that this machine can simulate and render headless."""

from __future__ import annotations

import argparse

__all__ = ("register",)


def register(
    subparsers: argparse._SubParsersAction[argparse.ArgumentParser], help: str
) -> None:
    """Add the ``doctor`` subcommand.

    Args:
        subparsers: the ``lucy`` subparser collection.
        help: its one line in ``lucy --help`` (from :mod:`executive.cli`).
    """
    parser = subparsers.add_parser(
        "doctor",
        help=help,
        description="Print library versions and render one frame offscreen.",
    )
    parser.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    # Imported here: `lucy --help` and the other subcommands start without it.
    from world.environment import check_environment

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
