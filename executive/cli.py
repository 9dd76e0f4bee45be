"""The ``lucy`` command: one parser, one subcommand module per verb.

Bad input anywhere below (a malformed file, a missing path, an unknown name) is an
:class:`common.errors.InputError`; it is printed as one line and ends the process
with exit code 2, without a traceback.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from types import ModuleType

from common.errors import InputError
from common.version import __version__
from executive.commands import campaign, demo, doctor, primitive, run, tree, view

__all__ = ("build_parser", "main")

#: Subcommand modules, in the order ``lucy --help`` lists them.
_COMMANDS: tuple[ModuleType, ...] = (
    doctor,
    run,
    campaign,
    tree,
    view,
    primitive,
    demo,
)


def build_parser() -> argparse.ArgumentParser:
    """Build the argument parser with every subcommand.

    Returns:
        The top-level parser; each subcommand sets ``func`` on the namespace.
    """
    parser = argparse.ArgumentParser(
        prog="lucy",
        description=(
            "Lucy: domestic mobile manipulation on a simulated Toyota HSR with "
            "movement primitives, whole-body motion and behaviour trees."
        ),
    )
    parser.add_argument("--version", action="version", version=f"lucy {__version__}")
    subparsers = parser.add_subparsers(title="commands", metavar="COMMAND")
    subparsers.required = True
    for module in _COMMANDS:
        module.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``lucy`` with ``argv`` (default: the process arguments).

    Args:
        argv: arguments without the program name.

    Returns:
        The exit code: 0 success, 1 a task or check that failed, 2 bad input.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        code: int = args.func(args)
    except InputError as exc:
        print(f"lucy: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("lucy: interrupted", file=sys.stderr)
        return 130
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
