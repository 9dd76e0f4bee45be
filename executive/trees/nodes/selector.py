"""``selector: NAME``: children in priority order until one does not fail.

The stock py_trees ``Selector`` (a fallback).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import py_trees
from py_trees.behaviour import Behaviour

from executive.trees.nodes.composite import parse_memory
from executive.trees.nodes.context import ParseContext
from executive.trees.nodes.kind import BuildContext, Location, NodeKind, NodeSpec

__all__ = ("SelectorKind", "SelectorSpec")


@dataclass(frozen=True, slots=True, kw_only=True)
class SelectorSpec:
    """A ``selector``: children in priority order until one does not fail.

    Attributes:
        name: the node name.
        memory: resume at the RUNNING child (``True``) or re-check higher
            priorities every tick (``False``).
        children: at least one.
        where: file and line.
    """

    kind: ClassVar[str] = "selector"

    name: str
    memory: bool
    children: tuple[NodeSpec, ...]
    where: Location


class SelectorKind(NodeKind[SelectorSpec]):
    """``selector: NAME`` with ``memory:`` (required) and ``children:``."""

    name = SelectorSpec.kind
    keys = ("selector", "memory", "children")
    spec_type = SelectorSpec

    def parse(self, raw: Mapping[str, Any], ctx: ParseContext) -> SelectorSpec:
        """Parse a selector (see :meth:`NodeKind.parse`)."""
        name = ctx.name(raw, self.name, default=self.name, line=ctx.where.line)
        memory = parse_memory(raw, ctx, kind=self.name, name=name)
        children = ctx.children(raw, kind=self.name, name=name)
        return SelectorSpec(
            name=name, memory=memory, children=children, where=ctx.where
        )

    def build(self, spec: SelectorSpec, builder: BuildContext) -> Behaviour:
        """Build a py_trees ``Selector`` (see :meth:`NodeKind.build`)."""
        return py_trees.composites.Selector(
            name=spec.name,
            memory=spec.memory,
            children=[builder.build(child) for child in spec.children],
        )
