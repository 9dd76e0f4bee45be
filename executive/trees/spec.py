"""Frozen specs of a task tree, as :func:`~executive.trees.loader.load_tree` gives.

A spec is the validated, include-expanded, argument-substituted tree: every skill
name is registered, every ``params:`` mapping is already the skill's ``Params``
instance, and every node remembers the file and line it came from. Building
(:func:`executive.trees.builder.build_tree`) turns a spec into py_trees behaviours and
cannot fail on user input.

This module holds the whole tree (:class:`TreeSpec`) and the walk over its nodes
(:func:`iter_nodes`), which works for every node kind through
:attr:`NodeSpec.children`. Each node kind's spec lives with its kind in
:mod:`executive.trees.nodes`; the built-in ones are re-exported here so this stays
the one module to import spec types from.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from executive.trees.args import ArgValue
from executive.trees.nodes.decorator import (
    DecoratorKind,
    DecoratorSettings,
    DecoratorSpec,
    NoSettings,
)
from executive.trees.nodes.kind import NAME_PATTERN, Location, NodeSpec
from executive.trees.nodes.parallel import ParallelPolicyKind, ParallelSpec
from executive.trees.nodes.repeat import RepeatSettings
from executive.trees.nodes.retry import RetrySettings
from executive.trees.nodes.selector import SelectorSpec
from executive.trees.nodes.sequence import SequenceSpec
from executive.trees.nodes.skill import SkillSpec
from executive.trees.nodes.timeout import TimeoutSettings
from executive.trees.success import Held, SuccessCriterion
from skills.failure import NODE_PATH_SEPARATOR

__all__ = (
    "NAME_PATTERN",
    "ArgValue",
    "DecoratorKind",
    "DecoratorSettings",
    "DecoratorSpec",
    "Location",
    "NoSettings",
    "NodeSpec",
    "ParallelPolicyKind",
    "ParallelSpec",
    "RepeatSettings",
    "RetrySettings",
    "SelectorSpec",
    "SequenceSpec",
    "SkillSpec",
    "TimeoutSettings",
    "TreeSpec",
    "children_of",
    "iter_nodes",
)


@dataclass(frozen=True, slots=True, kw_only=True)
class TreeSpec:
    """A whole task tree file, validated.

    Attributes:
        name: the tree's name (``name:``).
        source: the root file.
        args: the arguments the tree was loaded with, defaults applied.
        root: the root node.
        files: every file read, the root first, then includes in order.
        success: what the referee checks after a run (the file's ``success:``):
            :class:`~executive.trees.success.Held` (the object stays in the
            gripper) or :class:`~executive.trees.success.Placed` (it stands where
            it was put).
    """

    name: str
    source: Path
    args: Mapping[str, ArgValue]
    root: NodeSpec
    files: tuple[Path, ...]
    success: SuccessCriterion = field(default_factory=Held)


def children_of(spec: NodeSpec) -> tuple[NodeSpec, ...]:
    """Return a node's children (a decorator has one, a skill none).

    Args:
        spec: any node spec.
    """
    return spec.children


def iter_nodes(spec: NodeSpec, prefix: str = "") -> Iterator[tuple[str, NodeSpec]]:
    """Walk a spec depth first, parents before children.

    Args:
        spec: the subtree's root.
        prefix: the path of ``spec``'s parent ("" for the tree's root).

    Yields:
        ``(node path, spec)``, the path as :func:`skills.failure.node_path` will
        give it for the built node.
    """
    path = spec.name if not prefix else f"{prefix}{NODE_PATH_SEPARATOR}{spec.name}"
    yield path, spec
    for child in children_of(spec):
        yield from iter_nodes(child, path)
