"""What a node kind's parse gets: the node's place, the tree's arguments, helpers.

The loader makes one :class:`ParseContext` per node. Node kinds read raw values
through it (so ``{name}`` arguments are substituted the same way everywhere),
validate names, flags and settings with it, and parse their children with
:meth:`ParseContext.node` and :meth:`ParseContext.children` (so includes and the
unique-sibling-name rule apply to every kind). Every error is an
:class:`executive.errors.TreeError` subclass with the file and line.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

from common.errors import ConfigError, did_you_mean
from common.yaml_spec import line_of, parse_spec
from executive.errors import (
    EmptyCompositeError,
    TreeError,
    TreeKeyError,
    TreeValueError,
)
from executive.trees.args import ArgValue, plain_scalar, substitute, substitute_deep
from executive.trees.nodes.kind import NAME_PATTERN, Location, NodeSpec
from executive.trees.registry import SkillRegistry

__all__ = (
    "DUPLICATE_SUFFIX",
    "ParseContext",
    "check_keys",
    "check_name",
    "unique_names",
)

T = TypeVar("T")

#: Suffix for the 2nd, 3rd, ... sibling of one name ("retreat#2"), so node paths
#: stay unique; ``#`` cannot appear in a written name.
DUPLICATE_SUFFIX = "#"


def check_keys(
    raw: Mapping[Any, Any],
    allowed: Sequence[str],
    *,
    what: str,
    source: Path,
    error: type[TreeError] = TreeKeyError,
    line: int | None = None,
) -> None:
    """Reject a key that ``allowed`` does not list.

    Args:
        raw: the mapping from the YAML file.
        allowed: its valid keys, listed in the message.
        what: what the mapping is, for the message ("skill node").
        source: the file.
        error: the error to raise.
        line: the line to report when the key's own is unknown.

    Raises:
        TreeError: (``error``) the first unknown key, at its line.
    """
    for key in raw:
        if key not in allowed:
            raise error(
                f"unknown key {key!r} in {what}",
                name=str(key),
                source=source,
                line=line_of(raw, (key,)) or line,
                choices=allowed,
                fix=did_you_mean(str(key), allowed)
                or "Remove it or correct its spelling",
            )


def check_name(
    value: Any, default: str | None, *, source: Path, line: int | None
) -> str:
    """Validate a node name (``None`` gives ``default``).

    Args:
        value: the written name, arguments substituted, or ``None``.
        default: the name when none is written; ``None``: a name is required.
        source: the file.
        line: the name's line.

    Returns:
        The name.

    Raises:
        TreeValueError: no name where one is required, or not a valid name.
    """
    if value is None:
        if default is None:
            raise TreeValueError(
                "a name is required here", source=source, line=line, fix="Add a name"
            )
        return default
    if not isinstance(value, str) or re.fullmatch(NAME_PATTERN, value) is None:
        raise TreeValueError(
            f"invalid node name {value!r}",
            name=str(value),
            source=source,
            line=line,
            fix="Use letters, digits, '_', '.' and '-' only (no '/', '#' or spaces)",
        )
    return value


@dataclass(frozen=True, slots=True, kw_only=True)
class ParseContext:
    """The parsing context of one node.

    Attributes:
        where: the node's file and line.
        args: the arguments of the node's file, bound.
        skills: the skills ``skill:`` may name.
        parse_child: the loader's node parser (raw node, fallback line -> spec);
            node kinds call :meth:`node` instead.
    """

    where: Location
    args: Mapping[str, ArgValue]
    skills: SkillRegistry
    parse_child: Callable[[Any, int | None], NodeSpec]

    @property
    def source(self) -> Path:
        """The node's file."""
        return self.where.source

    def node(self, raw: Any, line: int | None) -> NodeSpec:
        """Parse a child node of any kind (or an include).

        Args:
            raw: the child's value in the YAML file.
            line: the line to report when ``raw`` carries none.

        Returns:
            The child's spec.
        """
        return self.parse_child(raw, line)

    def children(
        self, raw: Mapping[str, Any], *, kind: str, name: str
    ) -> tuple[NodeSpec, ...]:
        """Parse the list under ``children:``; siblings of one name are numbered.

        The second and later siblings named ``retreat`` become ``retreat#2``,
        ``retreat#3``, ... so node paths stay unique.

        Args:
            raw: the composite's mapping.
            kind: the composite's kind, for messages.
            name: the composite's name, for messages.

        Returns:
            At least one child.

        Raises:
            EmptyCompositeError: no ``children:`` or an empty list.
            TreeValueError: ``children:`` is not a list.
        """
        value = raw.get("children")
        if value is None or (isinstance(value, Sequence) and not value):
            raise EmptyCompositeError(
                f"{kind} {name!r} has no children",
                name=name,
                source=self.source,
                line=line_of(raw, ("children",)) or self.where.line,
                fix="Give it at least one child under children:",
            )
        if not isinstance(value, Sequence) or isinstance(value, str):
            raise TreeValueError(
                f"children of {kind} {name!r} must be a list of nodes",
                name="children",
                source=self.source,
                line=line_of(raw, ("children",)),
            )
        parsed = [
            self.node(item, line_of(value, (index,)))
            for index, item in enumerate(value)
        ]
        return unique_names(parsed)

    def scalar(self, parent: Any, key: str | int) -> Any:
        """Return ``parent[key]`` with arguments substituted (``None`` if absent).

        Args:
            parent: a mapping or list from the YAML file.
            key: the key or index of the value.

        Raises:
            TreeArgumentError: a reference to an undeclared argument.
        """
        if isinstance(parent, Mapping):
            value = parent.get(key)
        else:
            value = parent[key] if isinstance(key, int) and key < len(parent) else None
        if isinstance(value, str):
            return substitute(
                value, self.args, source=self.source, line=line_of(parent, (key,))
            )
        return plain_scalar(value)

    def substituted(self, data: Any, *, line: int | None) -> Any:
        """Return a copy of a YAML mapping or list with arguments substituted.

        Args:
            data: the value from the YAML file (ruamel nodes keep their lines).
            line: the line to report for values that carry none.

        Raises:
            TreeArgumentError: a reference to an undeclared argument.
        """
        return substitute_deep(data, self.args, source=self.source, line=line)

    def name(
        self,
        parent: Mapping[str, Any],
        key: str,
        *,
        default: str | None,
        line: int | None = None,
    ) -> str:
        """Return the node name written under ``parent[key]``, validated.

        Args:
            parent: the node's mapping.
            key: the key holding the name (``name``, or a composite's kind key).
            default: the name when none is written; ``None``: required.
            line: the line to report (default: the key's).

        Raises:
            TreeValueError: a missing required name, or an invalid one.
        """
        return check_name(
            self.scalar(parent, key),
            default,
            source=self.source,
            line=line_of(parent, (key,)) if line is None else line,
        )

    def flag(self, parent: Mapping[str, Any], key: str) -> bool:
        """Return ``parent[key]``, which must be ``true`` or ``false``.

        Args:
            parent: the node's mapping (``key`` is in it).
            key: the flag's key.

        Raises:
            TreeValueError: not a bool.
        """
        value = self.scalar(parent, key)
        if not isinstance(value, bool):
            raise TreeValueError(
                f"{key} must be true or false, got {value!r}",
                name=key,
                source=self.source,
                line=line_of(parent, (key,)),
                choices=("true", "false"),
            )
        return value

    def fields(
        self,
        cls: type[T],
        data: Mapping[str, Any],
        *,
        error: type[TreeError],
        name: str,
        what: str,
        line: int | None,
    ) -> T:
        """Validate a settings or params mapping into the frozen dataclass ``cls``.

        Keys are checked here, before the values: an unknown key is reported
        first (a misspelt required key names the typo, not the key it lacks),
        and both unknown and missing keys list every valid key. The values are
        then validated once, by :func:`common.yaml_spec.parse_spec`.

        Args:
            cls: a frozen dataclass with ``__pydantic_config__ = SPEC_CONFIG``.
            data: the mapping, arguments substituted.
            error: the error to raise.
            name: what owns the mapping (the skill or the decorator kind).
            what: what the mapping is, for messages ("params of skill 'align'").
            line: the mapping's line, reported when a value carries none.

        Returns:
            The validated instance.

        Raises:
            TreeError: (``error``) an unknown or missing key, or a value pydantic
                rejects, with its line.
            TypeError: ``cls`` is not a dataclass.
        """
        if not dataclasses.is_dataclass(cls):
            raise TypeError(f"{cls!r} is not a dataclass")  # a node kind's bug
        fields = dataclasses.fields(cls)
        allowed = tuple(f.name for f in fields)
        check_keys(data, allowed, what=what, source=self.source, error=error, line=line)
        for field in fields:
            required = (
                field.default is dataclasses.MISSING
                and field.default_factory is dataclasses.MISSING
            )
            if required and field.name not in data:
                raise error(
                    f"missing required key {field.name!r} in {what}",
                    name=field.name,
                    source=self.source,
                    line=line,
                    choices=allowed,
                    fix=f"Add {field.name}:",
                )
        try:
            return parse_spec(cls, data, source=self.source, what=what)
        except ConfigError as exc:
            # Key errors inside nested dataclasses already say ``what``.
            problem = exc.problem if what in exc.problem else f"{what}: {exc.problem}"
            raise error(
                problem,
                name=name,
                source=self.source,
                line=exc.line if exc.line is not None else line,
                choices=exc.choices,
                fix=exc.fix,
            ) from exc


def unique_names(children: Sequence[NodeSpec]) -> tuple[NodeSpec, ...]:
    """Number siblings of one name: the second ``retreat`` becomes ``retreat#2``.

    Args:
        children: sibling specs, in order.
    """
    seen: dict[str, int] = {}
    unique: list[NodeSpec] = []
    for child in children:
        count = seen.get(child.name, 0) + 1
        seen[child.name] = count
        unique.append(
            child
            if count == 1
            else dataclasses.replace(
                child, name=f"{child.name}{DUPLICATE_SUFFIX}{count}"
            )
        )
    return tuple(unique)
