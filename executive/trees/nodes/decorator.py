"""What every decorator kind shares: one child, settings as the kind's value.

A decorator node is ``KIND: {settings}`` (``~`` or ``{}`` when it takes none), an
optional ``name:`` and one ``child:``. :class:`DecoratorNodeKind` parses that once
for every decorator; a decorator kind gives its settings class and how to wrap the
built child (:meth:`DecoratorNodeKind.decorate`).
"""

from __future__ import annotations

import abc
import dataclasses
import enum
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from py_trees.behaviour import Behaviour

from common.yaml_spec import SPEC_CONFIG, line_of
from executive.errors import TreeKeyError, TreeValueError
from executive.trees.nodes.context import ParseContext
from executive.trees.nodes.kind import BuildContext, Location, NodeKind, NodeSpec

__all__ = (
    "DecoratorKind",
    "DecoratorNodeKind",
    "DecoratorSettings",
    "DecoratorSpec",
    "NoSettings",
    "parse_child",
    "parse_settings",
)


class DecoratorKind(enum.StrEnum):
    """The built-in decorators (``docs/trees.md`` gives their tables)."""

    #: Re-run the child after a failure, up to ``attempts`` runs in all.
    RETRY = "retry"
    #: Fail the child when it is still RUNNING ``duration_s`` of sim time after entry.
    TIMEOUT = "timeout"
    #: Run the child until it has succeeded ``times`` times; a failure fails.
    REPEAT = "repeat"
    #: Re-run the child after every failure, without limit.
    UNTIL_SUCCESS = "until_success"
    #: Swap SUCCESS and FAILURE.
    INVERTER = "inverter"
    #: Report a failure of the child as SUCCESS (an optional step).
    FAILURE_IS_SUCCESS = "failure_is_success"


@dataclass(frozen=True, slots=True, kw_only=True)
class DecoratorSettings:
    """Base of every decorator's settings: a frozen dataclass parsed by pydantic.

    A subclass is a ``@dataclass(frozen=True, slots=True, kw_only=True)`` whose
    fields are the keys of the decorator's value (units in names, ranges as
    ``Annotated[..., Field(...)]``); unknown keys are errors.
    """

    __pydantic_config__ = SPEC_CONFIG


@dataclass(frozen=True, slots=True, kw_only=True)
class NoSettings(DecoratorSettings):
    """The settings of a decorator that takes none (``inverter: {}``)."""


@dataclass(frozen=True, slots=True, kw_only=True)
class DecoratorSpec:
    """A decorator around one child.

    Attributes:
        name: the node name.
        kind: which decorator: its node kind's name (a :class:`DecoratorKind` for
            the built-in ones).
        settings: its settings (the type its kind parses).
        child: the decorated node.
        where: file and line.
    """

    name: str
    kind: str
    settings: DecoratorSettings
    child: NodeSpec
    where: Location

    @property
    def children(self) -> tuple[NodeSpec, ...]:
        """The decorated node, alone."""
        return (self.child,)


SettingsT = TypeVar("SettingsT", bound=DecoratorSettings)


class DecoratorNodeKind(NodeKind[DecoratorSpec], Generic[SettingsT]):
    """A decorator kind: ``KIND: {settings}``, ``name:`` and ``child:``.

    Contract (on top of :class:`NodeKind`'s): a subclass sets :attr:`name` (a
    :class:`DecoratorKind` member for the built-in ones, which the spec's ``kind``
    then is), :attr:`keys` (``(name, "name", "child")``) and
    :attr:`settings_type`, and implements :meth:`decorate`. The template
    :meth:`parse` validates the settings against :attr:`settings_type`, the name
    (default: the kind's name) and the child; :meth:`build` builds the child and
    passes it to :meth:`decorate`.
    """

    spec_type = DecoratorSpec
    #: The settings class the kind's value is parsed into.
    settings_type: type[SettingsT]

    @abc.abstractmethod
    def decorate(self, child: Behaviour, settings: SettingsT, name: str) -> Behaviour:
        """Wrap a built child.

        Args:
            child: the built child.
            settings: the node's settings.
            name: the node name.

        Returns:
            The decorator behaviour.
        """

    def parse(self, raw: Mapping[str, Any], ctx: ParseContext) -> DecoratorSpec:
        """Parse a decorator node (see :meth:`NodeKind.parse`)."""
        settings = parse_settings(raw, ctx, kind=str(self.name), cls=self.settings_type)
        name = ctx.name(raw, "name", default=str(self.name))
        child = parse_child(
            raw, ctx, kind=str(self.name), name=name, role="the node it decorates"
        )
        return DecoratorSpec(
            name=name, kind=self.name, settings=settings, child=child, where=ctx.where
        )

    def build(self, spec: DecoratorSpec, builder: BuildContext) -> Behaviour:
        """Build the child, then :meth:`decorate` it (see :meth:`NodeKind.build`).

        Raises:
            TypeError: the spec's settings are not a :attr:`settings_type`.
        """
        settings = spec.settings
        if not isinstance(settings, self.settings_type):
            raise TypeError(
                f"{self.name} takes {self.settings_type.__name__}, "
                f"got {type(settings).__name__}"
            )
        return self.decorate(builder.build(spec.child), settings, spec.name)


T = TypeVar("T")


def parse_settings(
    raw: Mapping[str, Any],
    ctx: ParseContext,
    *,
    kind: str,
    cls: type[T],
    example: str = "{...}",
) -> T:
    """Parse a node's settings, written as its kind's value (``retry: {attempts: 3}``).

    ``~`` means no settings given (the defaults apply).

    Args:
        raw: the node's mapping.
        ctx: its parsing context.
        kind: the kind key, whose value holds the settings.
        cls: the settings dataclass (``__pydantic_config__ = SPEC_CONFIG``).
        example: the settings shown in the fix of a value that is no mapping.

    Raises:
        TreeValueError: not a mapping, or a key or value the settings reject.
    """
    value = raw[kind]
    if value is None:
        value = {}
    if not isinstance(value, Mapping):
        raise TreeValueError(
            f"{kind} takes a mapping of settings, got {value!r}",
            name=kind,
            source=ctx.source,
            line=ctx.where.line,
            choices=tuple(f.name for f in dataclasses.fields(cls)),  # type: ignore[arg-type]
            fix=f"Write e.g. {kind}: {example}",
        )
    return ctx.fields(
        cls,
        ctx.substituted(value, line=ctx.where.line),
        error=TreeValueError,
        name=kind,
        what=f"{kind} settings",
        line=ctx.where.line,
    )


def parse_child(
    raw: Mapping[str, Any], ctx: ParseContext, *, kind: str, name: str, role: str
) -> NodeSpec:
    """Parse the one node under ``child:``, which must be written.

    Args:
        raw: the node's mapping.
        ctx: its parsing context.
        kind: the node's kind, for the message.
        name: the node's name, for the message.
        role: what the child is, for the fix ("the node it decorates").

    Raises:
        TreeKeyError: no ``child:``.
    """
    if "child" not in raw:
        raise TreeKeyError(
            f"{kind} {name!r} needs a child",
            name="child",
            source=ctx.source,
            line=ctx.where.line,
            fix=f"Add child: with {role}",
        )
    return ctx.node(raw["child"], line_of(raw, ("child",)))
