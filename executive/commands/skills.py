"""``lucy skills``: the registered skills, their parameters, types, defaults, units."""

from __future__ import annotations

import argparse

__all__ = ("register",)


def register(
    subparsers: argparse._SubParsersAction[argparse.ArgumentParser], help: str
) -> None:
    """Add the ``skills`` subcommand.

    Args:
        subparsers: the ``lucy`` subparser collection.
        help: its one line in ``lucy --help`` (from :mod:`executive.cli`).
    """
    parser = subparsers.add_parser(
        "skills",
        help=help,
        description=(
            "List every skill a task tree may name (skill: NAME), with its "
            "blackboard ports and each parameter's type, default and unit, read "
            "from the code."
        ),
    )
    parser.add_argument("names", nargs="*", help="only these skills (default: all)")
    parser.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    from executive.trees import default_registry
    from executive.trees.skill_docs import skill_docs

    registry = default_registry()
    for name in args.names:
        registry.get(name)  # an unknown name: one line with the valid ones
    for doc in skill_docs(registry):
        if args.names and doc.name not in args.names:
            continue
        print(f"{doc.name}: {doc.summary}")
        for label, ports in (("reads", doc.inputs), ("writes", doc.outputs)):
            if ports:
                print(f"  {label}: " + ", ".join(f"{p} ({k})" for p, k in ports))
        for p in doc.params:
            unit = f" [{p.unit}]" if p.unit else ""
            print(f"  {p.name}{unit}: {p.type} = {p.default}")
            if p.description:
                print(f"      {p.description}")
        print()
    return 0
