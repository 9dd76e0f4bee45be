"""The ``lucy`` command: one parser, one subcommand module per verb.

Start-up is kept fast: :func:`main` imports only the module of the subcommand it
runs (the others appear in ``lucy --help`` with their one line from
:data:`COMMANDS`), and each subcommand module imports the simulation stack inside
its handler, so ``lucy --version`` and ``lucy --help`` load no simulation code
(``python -m benchmarks startup`` measures it).

Bad input anywhere below (a malformed file, a missing path, an unknown name) is an
:class:`common.errors.InputError`; it is printed as one line and ends the process
with exit code 2, without a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import typing
from collections.abc import Sequence

from common.errors import InputError
from common.version import __version__

__all__ = ("COMMANDS", "LucyArgumentParser", "build_parser", "main")

#: Subcommands in the order ``lucy --help`` lists them: name, module, one line.
COMMANDS: tuple[tuple[str, str, str], ...] = (
    (
        "doctor",
        "executive.commands.doctor",
        "check MuJoCo, Pinocchio and headless rendering on this machine",
    ),
    (
        "run",
        "executive.commands.run",
        "run a task tree on a scene with an object and judge it",
    ),
    (
        "campaign",
        "executive.commands.campaign",
        "run a campaign of trials (resumable) and write its report",
    ),
    (
        "replay",
        "executive.commands.replay",
        "run one campaign trial again from its record and check it is the same",
    ),
    (
        "report",
        "executive.commands.report",
        "write the report of a campaign directory again",
    ),
    ("tree", "executive.commands.tree", "validate a task tree file and print it"),
    (
        "skills",
        "executive.commands.skills",
        "list the skills trees may name, with their parameters and units",
    ),
    (
        "view",
        "executive.commands.view",
        "render a scene with an object: overview and head camera side by side",
    ),
    (
        "primitive",
        "executive.commands.primitive",
        "learn, roll out and plot movement primitives (DMPs)",
    ),
    (
        "demo",
        "executive.commands.demo",
        "record demonstrations by tracking an ArUco board with the head camera",
    ),
)


class LucyArgumentParser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line and exit code 2.

    argparse prints the usage and the error on two or more lines; a flag with a
    bad value here gives one line naming the flag, the value and the valid range
    or choices, like every other bad input of ``lucy``.
    """

    def error(self, message: str) -> typing.NoReturn:
        """Print ``message`` as one line and exit with code 2.

        Args:
            message: argparse's message.
        """
        one_line = " ".join(message.split())
        self.exit(2, f"{self.prog}: error: {one_line} (see {self.prog} --help)\n")


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """Build the argument parser.

    Args:
        only: register just this subcommand in full (its module is imported);
            the others get a placeholder with their one line of help. ``None``
            registers every subcommand in full (for tests and docs).

    Returns:
        The top-level parser; the registered subcommand sets ``func``.
    """
    parser = LucyArgumentParser(
        prog="lucy",
        description=(
            "Lucy: domestic mobile manipulation on a simulated Toyota HSR with "
            "movement primitives, whole-body motion and behaviour trees."
        ),
    )
    parser.add_argument("--version", action="version", version=f"lucy {__version__}")
    subparsers = parser.add_subparsers(
        title="commands", metavar="COMMAND", parser_class=LucyArgumentParser
    )
    subparsers.required = True
    for name, module, help in COMMANDS:
        if only is None or name == only:
            importlib.import_module(module).register(subparsers, help)
        else:
            subparsers.add_parser(name, help=help)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``lucy`` with ``argv`` (default: the process arguments).

    Args:
        argv: arguments without the program name.

    Returns:
        The exit code: 0 success, 1 a task or check that failed, 2 bad input.
    """
    args_in = list(sys.argv[1:] if argv is None else argv)
    command = next((a for a in args_in if not a.startswith("-")), "")
    known = {name for name, _, _ in COMMANDS}
    parser = build_parser(only=command if command in known else "")
    args = parser.parse_args(args_in)
    try:
        code: int = args.func(args)
    except InputError as exc:
        print(f"lucy: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("lucy: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader went away (`lucy tree ... | head`): stop quietly, as Unix
        # tools do; point stdout at devnull so the interpreter's final flush
        # does not raise again.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
