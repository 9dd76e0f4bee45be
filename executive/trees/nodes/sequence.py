"""``sequence: NAME``: children in order while they succeed (py_trees ``Sequence``)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import py_trees
from py_trees.behaviour import Behaviour

from executive.trees.nodes.composite import parse_memory
from executive.trees.nodes.context import ParseContext
from executive.trees.nodes.kind import BuildContext, Location, NodeKind, NodeSpec

__all__ = ("SequenceKind", "SequenceSpec")


@dataclass(frozen=True, slots=True, kw_only=True)
class SequenceSpec:
    """A ``sequence``: children in order until one does not succeed.

    Attributes:
        name: the node name.
        memory: resume at the RUNNING child (``True``) or re-tick from the first
            child every tick (``False``).
        children: at least one.
        where: file and line.
    """

    kind: ClassVar[str] = "sequence"

    name: str
    memory: bool
    children: tuple[NodeSpec, ...]
    where: Location


class SequenceKind(NodeKind[SequenceSpec]):
    """``sequence: NAME`` with ``memory:`` (required) and ``children:``."""

    name = SequenceSpec.kind
    keys = ("sequence", "memory", "children")
    spec_type = SequenceSpec

    def parse(self, raw: Mapping[str, Any], ctx: ParseContext) -> SequenceSpec:
        """Parse a sequence (see :meth:`NodeKind.parse`)."""
        name = ctx.name(raw, self.name, default=self.name, line=ctx.where.line)
        memory = parse_memory(raw, ctx, kind=self.name, name=name)
        children = ctx.children(raw, kind=self.name, name=name)
        return SequenceSpec(
            name=name, memory=memory, children=children, where=ctx.where
        )

    def build(self, spec: SequenceSpec, builder: BuildContext) -> Behaviour:
        """Build a py_trees ``Sequence`` (see :meth:`NodeKind.build`)."""
        return py_trees.composites.Sequence(
            name=spec.name,
            memory=spec.memory,
            children=[builder.build(child) for child in spec.children],
        )
