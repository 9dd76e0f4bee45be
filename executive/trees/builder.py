"""Specs -> py_trees behaviours, separate from running them (STYLE principle 4).

:func:`build_tree` turns a validated :class:`executive.trees.spec.TreeSpec` into a
tree of stock py_trees composites and decorators, :class:`SimTimeout` and skill
leaves: each node is built by its node kind (:mod:`executive.trees.nodes`), found
by the spec's ``kind``. A built tree can be inspected, drawn and ticked by hand in
a test without a runner.

The decorator factories the tree format maps onto live with their kinds and are
re-exported here with :func:`oneshot`; code that builds trees directly uses them.
"""

from __future__ import annotations

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import OneShotPolicy

from executive.errors import TreeKeyError
from executive.trees.nodes.failure_is_success import failure_is_success
from executive.trees.nodes.inverter import inverter
from executive.trees.nodes.kind import NodeKinds, NodeSpec
from executive.trees.nodes.registry import BUILTIN_NODE_KINDS
from executive.trees.nodes.repeat import repeat
from executive.trees.nodes.retry import retry
from executive.trees.nodes.timeout import timeout
from executive.trees.nodes.until_success import until_success
from executive.trees.registry import SkillRegistry
from executive.trees.spec import TreeSpec

__all__ = (
    "build_tree",
    "failure_is_success",
    "inverter",
    "oneshot",
    "repeat",
    "retry",
    "timeout",
    "until_success",
)


def build_tree(
    spec: TreeSpec | NodeSpec,
    registry: SkillRegistry,
    *,
    node_kinds: NodeKinds = BUILTIN_NODE_KINDS,
) -> Behaviour:
    """Build behaviours from a spec.

    Args:
        spec: a tree from :func:`executive.trees.loader.load_tree`, or one of its nodes.
        registry: the registry the spec was validated against.
        node_kinds: the node kinds the spec was loaded with.

    Returns:
        The root behaviour; call ``setup(context=...)`` on every node before
        ticking (the runner does).

    Raises:
        executive.errors.UnknownSkillError: a skill the registry lacks (only when
            a different registry than the loader's is passed).
        executive.errors.TreeKeyError: a node kind ``node_kinds`` lacks (only when
            they differ from the loader's).
    """
    builder = _Builder(skills=registry, node_kinds=node_kinds)
    return builder.build(spec.root if isinstance(spec, TreeSpec) else spec)


class _Builder:
    """Builds each node with its kind; the :class:`BuildContext` kinds get."""

    def __init__(self, *, skills: SkillRegistry, node_kinds: NodeKinds) -> None:
        self._skills = skills
        self._node_kinds = node_kinds

    @property
    def skills(self) -> SkillRegistry:
        return self._skills

    def build(self, spec: NodeSpec) -> Behaviour:
        kind = self._node_kinds.get(spec.kind)
        if kind is None:
            raise TreeKeyError(
                f"unknown node kind {spec.kind!r}",
                name=spec.kind,
                source=spec.where.source,
                line=spec.where.line,
                choices=tuple(self._node_kinds),
                fix="Build with the node kinds the tree was loaded with",
            )
        return kind.build_node(spec, self)


def oneshot(child: Behaviour, *, name: str = "oneshot") -> Behaviour:
    """Run ``child`` to success once; afterwards report SUCCESS without ticking it.

    Useful in code-built trees (calibration, a first look around); failures are
    retried on the next entry.

    Args:
        child: the node to run once.
        name: the node name.
    """
    return py_trees.decorators.OneShot(
        name=name, child=child, policy=OneShotPolicy.ON_SUCCESSFUL_COMPLETION
    )
