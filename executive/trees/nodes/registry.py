"""The built-in node kinds by name, and how to make a registry of node kinds.

Adding a node kind is one module in :mod:`executive.trees.nodes` and one line in
:data:`BUILTIN_NODE_KINDS` (and its row in ``docs/trees.md``). Code that wants a
kind of its own without changing this module passes
``node_kinds(*BUILTIN_NODE_KINDS.values(), MyKind())`` to ``load_tree`` and
``build_tree``.
"""

from __future__ import annotations

from types import MappingProxyType
from typing import Any

from executive.trees.nodes.failed_with import FailedWithKind
from executive.trees.nodes.failure_is_success import FailureIsSuccessKind
from executive.trees.nodes.inverter import InverterKind
from executive.trees.nodes.kind import NodeKind, NodeKinds
from executive.trees.nodes.parallel import ParallelKind
from executive.trees.nodes.recover import RecoverKind
from executive.trees.nodes.repeat import RepeatKind
from executive.trees.nodes.retry import RetryKind
from executive.trees.nodes.selector import SelectorKind
from executive.trees.nodes.sequence import SequenceKind
from executive.trees.nodes.skill import SkillKind
from executive.trees.nodes.timeout import TimeoutKind
from executive.trees.nodes.until_success import UntilSuccessKind

__all__ = ("BUILTIN_NODE_KINDS", "INCLUDE", "node_kinds")

#: The key of an include: special, the loader expands it (never a node kind).
INCLUDE = "include"


def node_kinds(*kinds: NodeKind[Any]) -> NodeKinds:
    """Make a read-only registry of node kinds, keyed by their names.

    Args:
        kinds: the node kinds, in the order messages list them.

    Returns:
        Name -> kind.

    Raises:
        ValueError: two kinds of one name, or a kind named ``include``.
    """
    registry: dict[str, NodeKind[Any]] = {}
    for kind in kinds:
        name = str(kind.name)
        if name == INCLUDE:
            raise ValueError(f"{INCLUDE!r} is reserved for includes, not a node kind")
        if name in registry:
            raise ValueError(
                f"two node kinds are named {name!r}: {registry[name]!r}, {kind!r}"
            )
        registry[name] = kind
    return MappingProxyType(registry)


#: Every built-in node kind by name, in the order docs/trees.md lists them.
BUILTIN_NODE_KINDS: NodeKinds = node_kinds(
    SequenceKind(),
    SelectorKind(),
    ParallelKind(),
    RetryKind(),
    TimeoutKind(),
    RepeatKind(),
    UntilSuccessKind(),
    InverterKind(),
    FailureIsSuccessKind(),
    SkillKind(),
    RecoverKind(),
    FailedWithKind(),
)
