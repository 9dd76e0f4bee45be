"""The node-kind contract: what a node spec is, and what a node kind must do.

A tree file's node is a mapping with one **kind** key (``sequence:``, ``retry:``,
``skill:``, ...). Each kind is a :class:`NodeKind` in its own module of
:mod:`executive.trees.nodes`; the loader and the builder know none of them by
name and dispatch through a mapping of kinds by name (:data:`NodeKinds`, the
built-in one is :data:`executive.trees.nodes.registry.BUILTIN_NODE_KINDS`).
``include:`` is not a node kind: the loader expands it into the included file's
root.
"""

from __future__ import annotations

import abc
import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar, Generic, Protocol, TypeVar

from py_trees.behaviour import Behaviour

from executive.trees.registry import SkillRegistry

if TYPE_CHECKING:
    from executive.trees.nodes.context import ParseContext

__all__ = (
    "NAME_PATTERN",
    "BuildContext",
    "Location",
    "NodeKind",
    "NodeKinds",
    "NodeSpec",
)

#: What a node name looks like: no ``/`` (it separates node paths), no spaces.
NAME_PATTERN = r"[A-Za-z0-9_][A-Za-z0-9_.\-]*"


@dataclass(frozen=True, slots=True, kw_only=True)
class Location:
    """Where a node was written.

    Attributes:
        source: the tree file.
        line: 1-based line of the node's first key, if known.
    """

    source: Path
    line: int | None

    def __str__(self) -> str:
        return f"{self.source}" if self.line is None else f"{self.source}:{self.line}"


class NodeSpec(Protocol):
    """A parsed node: a frozen dataclass that every node kind's spec satisfies.

    The loader renames specs with :func:`dataclasses.replace` (siblings of one
    name, named includes), so a spec must be a dataclass with a ``name`` field.
    """

    __dataclass_fields__: ClassVar[dict[str, dataclasses.Field[Any]]]

    @property
    def kind(self) -> str:
        """The node kind's name (its YAML kind key), as in the registry."""

    @property
    def name(self) -> str:
        """The node name; the last part of the node's path."""

    @property
    def children(self) -> tuple[NodeSpec, ...]:
        """The child nodes, in order (a decorator has one, a leaf none)."""

    @property
    def where(self) -> Location:
        """The file and line the node was written at."""


class BuildContext(Protocol):
    """What a node kind's :meth:`NodeKind.build` may use (the builder gives it)."""

    @property
    def skills(self) -> SkillRegistry:
        """The skills to build ``skill:`` leaves from."""

    def build(self, spec: NodeSpec) -> Behaviour:
        """Build a child node, whatever its kind.

        Args:
            spec: the child's spec.

        Returns:
            Its behaviour.
        """


SpecT = TypeVar("SpecT", bound=NodeSpec)


class NodeKind(abc.ABC, Generic[SpecT]):
    """One kind of tree node: its YAML key, its keys, how it parses and builds.

    Contract. A subclass sets the class attributes and implements the two abstract
    methods so that:

    - :attr:`name` is the kind key a node of this kind starts with (snake case,
      not ``include``); a registry holds it under that name;
    - :attr:`keys` lists every key such a node may have, the kind key first; the
      loader rejects any other key (listing these) before :meth:`parse` runs;
    - :meth:`parse` returns a :attr:`spec_type` whose ``kind`` is :attr:`name`,
      validates everything the node says (raising an
      :class:`executive.errors.TreeError` subclass with ``ctx.source`` and a line,
      the valid choices and the fix), substitutes arguments through ``ctx``, and
      parses child nodes only through ``ctx.node`` / ``ctx.children`` (so
      includes, arguments and unique sibling names work for every kind);
    - :meth:`build` turns a spec of this kind into a behaviour, building children
      with ``builder.build``; it cannot fail on user input (parsing checked it).

    The loader and the builder call the templates :meth:`parse_node` and
    :meth:`build_node`, which check that a kind keeps this contract.
    """

    #: The kind key in a tree file (``sequence``).
    name: ClassVar[str]
    #: Every key a node of this kind may have, the kind key first.
    keys: ClassVar[tuple[str, ...]]
    #: The spec class :meth:`parse` returns.
    spec_type: type[SpecT]

    @abc.abstractmethod
    def parse(self, raw: Mapping[str, Any], ctx: ParseContext) -> SpecT:
        """Parse one node of this kind.

        Args:
            raw: the node's mapping from the YAML file (its keys already checked
                against :attr:`keys`); ruamel nodes keep their lines.
            ctx: the node's location, the tree's arguments and skills, and the
                way to parse child nodes.

        Returns:
            The frozen spec.

        Raises:
            executive.errors.TreeError: anything wrong with the node.
        """

    @abc.abstractmethod
    def build(self, spec: SpecT, builder: BuildContext) -> Behaviour:
        """Build the behaviour of one spec of this kind.

        Args:
            spec: a spec :meth:`parse` returned.
            builder: builds the children; holds the skills.

        Returns:
            The behaviour, with its children attached.
        """

    def parse_node(self, raw: Mapping[str, Any], ctx: ParseContext) -> NodeSpec:
        """Parse ``raw`` and check the spec keeps the contract (the loader's entry).

        Args:
            raw: the node's mapping, its keys checked against :attr:`keys`.
            ctx: the node's parsing context.

        Returns:
            The spec :meth:`parse` returned.

        Raises:
            executive.errors.TreeError: anything wrong with the node.
            TypeError: the spec's ``kind`` is not :attr:`name` (a node kind's bug).
        """
        spec = self.parse(raw, ctx)
        if spec.kind != self.name:
            raise TypeError(
                f"node kind {self.name!r} parsed a spec of kind {spec.kind!r}"
            )
        return spec

    def build_node(self, spec: NodeSpec, builder: BuildContext) -> Behaviour:
        """Build ``spec`` after checking it is this kind's spec (the builder's entry).

        Args:
            spec: a node spec whose ``kind`` is :attr:`name`.
            builder: builds the children; holds the skills.

        Returns:
            The behaviour.

        Raises:
            TypeError: ``spec`` is not a :attr:`spec_type` (a registry that maps a
                name to the wrong kind).
        """
        if not isinstance(spec, self.spec_type):
            raise TypeError(
                f"node kind {self.name!r} builds {self.spec_type.__name__}, "
                f"got {type(spec).__name__}"
            )
        return self.build(spec, builder)

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"


#: Node kinds by name: what the loader and the builder dispatch through.
NodeKinds = Mapping[str, NodeKind[Any]]
