"""What ``sequence`` and ``selector`` share: the explicit ``memory:`` flag, the rest.

Both route their children in order, and both behave quite differently with and
without memory, so a tree must always say which it means (STYLE principle 7:
``memory=`` is always explicit). They parse and build the same way
(:class:`MemoryCompositeKind`); each keeps its own spec type so the two are told
apart by type.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar, TypeVar

from py_trees.behaviour import Behaviour

from executive.errors import TreeKeyError
from executive.trees.nodes.context import ParseContext
from executive.trees.nodes.kind import BuildContext, Location, NodeKind, NodeSpec

__all__ = ("MemoryCompositeKind", "MemoryCompositeSpec", "parse_memory")


@dataclass(frozen=True, slots=True, kw_only=True)
class MemoryCompositeSpec:
    """The fields of a sequence or a selector (each subclasses it with its ``kind``).

    Attributes:
        name: the node name.
        memory: resume at the RUNNING child (``True``) or re-tick from the first
            child every tick (``False``).
        children: at least one.
        where: file and line.
    """

    kind: ClassVar[str]

    name: str
    memory: bool
    children: tuple[NodeSpec, ...]
    where: Location


SpecT = TypeVar("SpecT", bound=MemoryCompositeSpec)


class MemoryCompositeKind(NodeKind[SpecT]):
    """A composite with ``memory:`` (required) and ``children:``, built as-is.

    A subclass names its kind (:attr:`name`, :attr:`keys`, :attr:`spec_type`)
    and the stock py_trees composite it builds (:attr:`composite`).
    """

    #: The py_trees composite class (``Sequence`` or ``Selector``).
    composite: ClassVar[type[Any]]

    def parse(self, raw: Mapping[str, Any], ctx: ParseContext) -> SpecT:
        """Parse the composite (see :meth:`NodeKind.parse`)."""
        name = ctx.name(raw, self.name, default=self.name, line=ctx.where.line)
        memory = parse_memory(raw, ctx, kind=self.name, name=name)
        children = ctx.children(raw, kind=self.name, name=name)
        return self.spec_type(
            name=name, memory=memory, children=children, where=ctx.where
        )

    def build(self, spec: SpecT, builder: BuildContext) -> Behaviour:
        """Build the py_trees composite (see :meth:`NodeKind.build`)."""
        behaviour: Behaviour = self.composite(
            name=spec.name,
            memory=spec.memory,
            children=[builder.build(child) for child in spec.children],
        )
        return behaviour


def parse_memory(
    raw: Mapping[str, Any], ctx: ParseContext, *, kind: str, name: str
) -> bool:
    """Return the composite's ``memory:``, which must be written.

    Args:
        raw: the composite's mapping.
        ctx: its parsing context.
        kind: ``sequence`` or ``selector``, for the message.
        name: the composite's name, for the message.

    Raises:
        TreeKeyError: no ``memory:``.
        TreeValueError: not ``true`` or ``false``.
    """
    if "memory" not in raw:
        raise TreeKeyError(
            f"{kind} {name!r} needs an explicit memory: true or false",
            name="memory",
            source=ctx.source,
            line=ctx.where.line,
            choices=("true", "false"),
            fix="memory: true resumes at the RUNNING child; memory: false "
            "re-ticks from the first child every tick",
        )
    return ctx.flag(raw, "memory")
