"""``lucy tree``: load and validate a task tree file, then print it.

Every problem in the file (an unknown skill, key or parameter, a wrong type, a
missing include, an include cycle, a composite without children, ...) is reported
as one line with file, line, the offending name and the valid choices, and exit
code 2, before anything runs.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from common.errors import InputError
from executive.commands.arguments import output_path

if TYPE_CHECKING:
    from executive.trees.spec import ArgValue

__all__ = ("parse_arg", "register")


def register(
    subparsers: argparse._SubParsersAction[argparse.ArgumentParser], help: str
) -> None:
    """Add the ``tree`` subcommand.

    Args:
        subparsers: the ``lucy`` subparser collection.
        help: its one line in ``lucy --help`` (from :mod:`executive.cli`).
    """
    parser = subparsers.add_parser(
        "tree",
        help=help,
        description=(
            "Load a task tree (configs/tasks/*.yaml), expand its includes, check "
            "every skill, key, parameter and blackboard key, and print the tree. "
            "Exit 0 when it is valid, 2 with one message when it is not."
        ),
    )
    parser.add_argument("file", help="the task tree YAML file")
    parser.add_argument(
        "--arg",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="a value for one of the tree's args (repeatable), e.g. object=noodles",
    )
    parser.add_argument(
        "--detail",
        action="store_true",
        help="print every node's settings, parameters and blackboard keys",
    )
    parser.add_argument(
        "--dot",
        type=output_path,
        metavar="F.dot",
        help="write the tree as Graphviz DOT (py_trees' export, with blackboard "
        "keys); render it with e.g. dot -Tpng F.dot -o F.png",
    )
    parser.set_defaults(func=_run)


def parse_arg(text: str) -> tuple[str, ArgValue]:
    """Parse ``NAME=VALUE``; the value is a bool, int, float or string.

    Args:
        text: the flag's value.

    Returns:
        ``(name, value)``.

    Raises:
        InputError: no ``=`` or an empty name.
    """
    name, sep, raw = text.partition("=")
    if not sep or not name:
        raise InputError(
            f"--arg takes NAME=VALUE, got {text!r}", fix="Write e.g. --arg object=mug"
        )
    value: ArgValue
    if raw in ("true", "false"):
        value = raw == "true"
    else:
        try:
            value = int(raw)
        except ValueError:
            try:
                value = float(raw)
            except ValueError:
                value = raw
    return name, value


def _run(args: argparse.Namespace) -> int:
    # Imported here: the skills (and the world below them) load only for this.
    import py_trees

    from executive.trees import build_tree, default_registry, load_tree
    from executive.trees.describe import describe_tree

    registry = default_registry()
    tree_args = dict(parse_arg(a) for a in args.arg)
    spec = load_tree(args.file, registry=registry, args=tree_args)
    root = build_tree(spec, registry)
    print(f"{spec.name}: valid ({len(spec.files)} file(s))")
    if args.detail:
        print("\n".join(describe_tree(spec)))
    else:
        print(py_trees.display.ascii_tree(root), end="")
    if args.dot is not None:
        graph = py_trees.display.dot_tree(root, with_blackboard_variables=True)
        try:
            args.dot.write_text(graph.to_string(), encoding="utf-8")
        except OSError as exc:
            raise InputError(f"could not write {args.dot}: {exc}") from None
        print(f"wrote {args.dot}")
    return 0
