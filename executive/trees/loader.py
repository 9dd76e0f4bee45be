"""Task tree files: read once, validated completely, before anything is built.

:func:`load_tree` reads a YAML tree file (``docs/trees.md`` describes the format),
checks its top-level keys, binds its arguments, expands its includes and parses
every node through its node kind (:mod:`executive.trees.nodes`: the loader knows
no kind but ``include``), then checks the data flow, and returns a frozen
:class:`executive.trees.spec.TreeSpec`. Every problem is a
:class:`executive.errors.TreeError` (a :class:`common.errors.ConfigError`) with the
file, the line, the offending name and the valid choices.
"""

from __future__ import annotations

import dataclasses
import functools
import os
import re
from collections.abc import Iterable, Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any

from common.errors import did_you_mean
from common.yaml_spec import line_of, load_yaml
from executive.errors import (
    IncludeCycleError,
    IncludeNotFoundError,
    TreeArgumentError,
    TreeKeyError,
    TreeValueError,
    UnwrittenKeyError,
)
from executive.trees.args import ARG_NAME_PATTERN, ArgValue, plain_scalar, substitute
from executive.trees.nodes.context import ParseContext, check_keys, check_name
from executive.trees.nodes.decorator import DecoratorKind, DecoratorSpec
from executive.trees.nodes.kind import Location, NodeKinds, NodeSpec
from executive.trees.nodes.registry import BUILTIN_NODE_KINDS, INCLUDE
from executive.trees.nodes.skill import SkillSpec
from executive.trees.registry import SkillRegistry
from executive.trees.spec import TreeSpec, iter_nodes
from executive.trees.success import (
    ROOM_CRITERIA,
    SUCCESS_CRITERIA,
    Held,
    SuccessCriterion,
)
from skills.keys import FAILURE

__all__ = (
    "NODE_KINDS",
    "TREE_KEYS",
    "load_tree",
    "validate_data_flow",
)

#: Top-level keys of a tree file.
TREE_KEYS: tuple[str, ...] = ("name", "description", "args", "success", "root")
#: What the referee checks after a run (``success:``; only the root file's counts).

#: The key that says what a node is (exactly one per node): every built-in node
#: kind, then ``include``.
NODE_KINDS: tuple[str, ...] = (*BUILTIN_NODE_KINDS, INCLUDE)

#: The keys an include allows (its kind key first).
_INCLUDE_KEYS: tuple[str, ...] = (INCLUDE, "name", "args")


def load_tree(
    path: str | Path,
    *,
    registry: SkillRegistry,
    args: Mapping[str, ArgValue] | None = None,
    provided_keys: Iterable[str] = (),
    node_kinds: NodeKinds = BUILTIN_NODE_KINDS,
) -> TreeSpec:
    """Read, expand and validate a task tree file.

    Args:
        path: the tree file.
        registry: the skills the tree may name.
        args: values for the tree's declared arguments (``--object mug``).
        provided_keys: blackboard keys the run writes before the first tick, so
            nodes may read them without a writer in the tree.
        node_kinds: the node kinds the tree may use, by name (``include`` is
            always there); pass the same to :func:`executive.trees.build_tree`.

    Returns:
        The validated spec.

    Raises:
        common.errors.ConfigError: the file is missing, empty or not YAML.
        executive.errors.TreeError: any problem in the tree (see ``docs/trees.md``,
            "Validation"), with file, line, name and choices.
    """
    loader = _Loader(registry, node_kinds)
    source = Path(path)
    name, bound, root, success = loader.load_file(source, dict(args or {}), (), None)
    spec = TreeSpec(
        name=name,
        source=source,
        args=MappingProxyType(bound),
        root=root,
        files=tuple(loader.files),
        success=success,
    )
    validate_data_flow(spec, provided_keys=provided_keys)
    return spec


def validate_data_flow(spec: TreeSpec, *, provided_keys: Iterable[str] = ()) -> None:
    """Check that every blackboard key some node reads is written somewhere.

    The check is static: it does not follow the order of ticks, only that a
    writer exists in the tree (or the run provides the key). Skills read their
    input ports and write their output ports and the failure key
    (:data:`skills.keys.FAILURE`); other node kinds declare what they touch with
    ``reads`` / ``writes`` on their spec (``failed_with``, ``recover``,
    ``timeout``).

    Args:
        spec: the tree.
        provided_keys: keys the run writes before the first tick.

    Raises:
        UnwrittenKeyError: a read key without a writer; lists the written keys.
    """
    nodes = list(iter_nodes(spec.root))
    written = set(provided_keys)
    for _, node in nodes:
        written.update(_writes(node))
    for path, node in nodes:
        optional = node.optional_inputs if isinstance(node, SkillSpec) else ()
        for key in _reads(node):
            if key not in written and key not in optional:
                raise UnwrittenKeyError(
                    key,
                    reader=path,
                    written=written,
                    source=node.where.source,
                    line=node.where.line,
                )


def _reads(node: NodeSpec) -> tuple[str, ...]:
    if isinstance(node, SkillSpec):
        return tuple(node.inputs.values())
    return tuple(getattr(node, "reads", ()))


def _writes(node: NodeSpec) -> tuple[str, ...]:
    if isinstance(node, SkillSpec):
        return (*node.outputs.values(), FAILURE)
    if isinstance(node, DecoratorSpec) and node.kind == DecoratorKind.TIMEOUT:
        return (FAILURE,)
    return tuple(getattr(node, "writes", ()))


@dataclasses.dataclass(frozen=True, slots=True, kw_only=True)
class _Scope:
    """What parsing one file needs: where it is, its arguments, the include chain."""

    source: Path
    args: Mapping[str, ArgValue]
    stack: tuple[Path, ...]


class _Loader:
    """Parses one tree file and its includes; collects the files it read."""

    def __init__(self, registry: SkillRegistry, node_kinds: NodeKinds) -> None:
        self.registry = registry
        self.node_kinds = node_kinds
        #: Every kind key a node may start with, for lookups and messages.
        self.kind_names: tuple[str, ...] = (*(str(k) for k in node_kinds), INCLUDE)
        self.files: list[Path] = []

    # ------------------------------------------------------------ files

    def load_file(
        self,
        path: Path,
        given: dict[str, ArgValue],
        stack: tuple[Path, ...],
        site: tuple[Location, Any] | None,
    ) -> tuple[str, dict[str, ArgValue], NodeSpec, SuccessCriterion]:
        """Parse a file; ``site`` is the including node's location and raw args.

        Returns:
            The tree's name, bound arguments, root node and success criterion.
        """
        resolved = path.resolve()
        if resolved in stack:
            assert site is not None  # the root file cannot already be on the stack
            raise IncludeCycleError(
                [*stack, resolved], source=site[0].source, line=site[0].line
            )
        data = load_yaml(path, what="task tree")
        self.files.append(path)
        if not isinstance(data, Mapping):
            raise TreeValueError(
                "a task tree file must be a mapping with name: and root:",
                source=path,
                line=line_of(data, ()),
                choices=TREE_KEYS,
            )
        check_keys(data, TREE_KEYS, what="task tree file", source=path)
        for key in ("name", "root"):
            if key not in data:
                raise TreeKeyError(
                    f"missing required key {key!r} in task tree file",
                    name=key,
                    source=path,
                    line=line_of(data, ()),
                    fix=f"Add {key}: at the top level",
                )
        name = check_name(
            data["name"], None, source=path, line=line_of(data, ("name",))
        )
        declared = _declared_args(data.get("args"), path, line_of(data, ("args",)))
        bound = _bind_args(declared, given, path, data, site)
        scope = _Scope(source=path, args=bound, stack=(*stack, resolved))
        root = self.node(scope, data["root"], line_of(data, ("root",)))
        success = _success(data, bound, path)
        return name, bound, root, success

    # ------------------------------------------------------------ nodes

    def node(self, scope: _Scope, raw: Any, line: int | None) -> NodeSpec:
        """Parse one node through its kind; ``line`` is used when ``raw`` has none."""
        if not isinstance(raw, Mapping) or not raw:
            raise TreeValueError(
                f"a tree node must be a mapping with one node kind, got {raw!r}",
                source=scope.source,
                line=line,
                choices=self.kind_names,
            )
        line = line_of(raw, ()) or line
        kinds = [key for key in raw if key in self.kind_names]
        if not kinds:
            first = str(next(iter(raw)))
            raise TreeKeyError(
                f"unknown node kind {first!r}",
                name=first,
                source=scope.source,
                line=line,
                choices=self.kind_names,
                fix=did_you_mean(first, self.kind_names)
                or "Start the node with one of the node kinds",
            )
        if len(kinds) > 1:
            raise TreeKeyError(
                f"node has several kinds ({', '.join(kinds)})",
                name=kinds[1],
                source=scope.source,
                line=line_of(raw, (kinds[1],)),
                choices=self.kind_names,
                fix="Give each node exactly one kind; nest the others as children",
            )
        kind = kinds[0]
        ctx = ParseContext(
            where=Location(source=scope.source, line=line),
            args=scope.args,
            skills=self.registry,
            parse_child=functools.partial(self.node, scope),
        )
        if kind == INCLUDE:
            check_keys(raw, _INCLUDE_KEYS, what=f"{kind} node", source=scope.source)
            return self.include(raw, ctx, scope)
        node_kind = self.node_kinds[kind]
        check_keys(raw, node_kind.keys, what=f"{kind} node", source=scope.source)
        return node_kind.parse_node(raw, ctx)

    def include(
        self, raw: Mapping[str, Any], ctx: ParseContext, scope: _Scope
    ) -> NodeSpec:
        """Parse the included file; its root node replaces the include."""
        rel = ctx.scalar(raw, INCLUDE)
        if not isinstance(rel, str) or not rel:
            raise TreeValueError(
                f"include: takes a file name, got {rel!r}",
                name=INCLUDE,
                source=ctx.source,
                line=ctx.where.line,
            )
        # normpath: an include of ../x.yaml reads as the file's own path
        target = Path(os.path.normpath(ctx.source.parent / rel))
        if not target.is_file():
            folder = target.parent
            available = (
                sorted(
                    os.path.relpath(p, ctx.source.parent) for p in folder.glob("*.yaml")
                )
                if folder.is_dir()
                else []
            )
            raise IncludeNotFoundError(
                target, available, source=ctx.source, line=ctx.where.line
            )
        args_raw = raw.get("args")
        if args_raw is None:
            args_raw = {}
        if not isinstance(args_raw, Mapping):
            raise TreeValueError(
                f"args: of an include must be a mapping, got {args_raw!r}",
                name="args",
                source=ctx.source,
                line=line_of(raw, ("args",)),
            )
        given: dict[str, ArgValue] = {
            str(arg): _scalar_arg(
                ctx.scalar(args_raw, arg),
                str(arg),
                ctx.source,
                line_of(args_raw, (arg,)),
            )
            for arg in args_raw
        }
        _, _, root, _ = self.load_file(
            target, given, scope.stack, (ctx.where, args_raw)
        )
        if "name" in raw:
            root = dataclasses.replace(root, name=ctx.name(raw, "name", default=None))
        return root


# ------------------------------------------------------------------ arguments


def _scalar_arg(value: Any, name: str, source: Path, line: int | None) -> ArgValue:
    value = plain_scalar(value)
    if not isinstance(value, (str, int, float, bool)):
        raise TreeArgumentError(
            f"argument {name!r} must be a scalar (string, number or bool), "
            f"got {value!r}",
            name=name,
            source=source,
            line=line,
        )
    return value


def _declared_args(
    raw: Any, source: Path, line: int | None
) -> dict[str, ArgValue | None]:
    if raw is None:
        return {}
    if not isinstance(raw, Mapping):
        raise TreeValueError(
            "args: must map argument names to defaults (null: required)",
            name="args",
            source=source,
            line=line,
        )
    declared: dict[str, ArgValue | None] = {}
    for name, default in raw.items():
        arg_line = line_of(raw, (name,))
        if not isinstance(name, str) or re.fullmatch(ARG_NAME_PATTERN, name) is None:
            raise TreeArgumentError(
                f"invalid argument name {name!r}",
                name=str(name),
                source=source,
                line=arg_line,
                fix="Use a Python-style identifier",
            )
        declared[name] = (
            None if default is None else _scalar_arg(default, name, source, arg_line)
        )
    return declared


def _bind_args(
    declared: Mapping[str, ArgValue | None],
    given: Mapping[str, ArgValue],
    source: Path,
    data: Mapping[str, Any],
    site: tuple[Location, Any] | None,
) -> dict[str, ArgValue]:
    """Combine declared defaults with given values; errors point at the caller."""
    where_source = source if site is None else site[0].source
    for arg in given:
        if arg not in declared:
            line = (
                line_of(data, ("args",)) if site is None else line_of(site[1], (arg,))
            )
            raise TreeArgumentError(
                f"{source.name} has no argument {arg!r}",
                name=arg,
                source=where_source,
                line=line,
                choices=tuple(declared),
                fix="Pass only the arguments the tree declares under args:",
            )
    bound: dict[str, ArgValue] = {}
    for arg, default in declared.items():
        value = given.get(arg, default)
        if value is None:
            line = line_of(data, ("args", arg)) if site is None else site[0].line
            raise TreeArgumentError(
                f"{source.name} needs argument {arg!r}",
                name=arg,
                source=where_source,
                line=line,
                choices=tuple(declared),
                fix=(
                    f"Pass it (e.g. --{arg} VALUE)"
                    if site is None
                    else f"Add {arg}: under the include's args:"
                ),
            )
        bound[arg] = value
    return bound


def _success(
    data: Mapping[str, Any], args: Mapping[str, ArgValue], path: Path
) -> SuccessCriterion:
    """The file's ``success:``: a criterion's name, or ``{name: {key: value}}``.

    Settings are strings and may use the tree's arguments (``{to}``).
    """
    raw = data.get("success", Held.name)
    line = line_of(data, ("success",))
    choices = (*SUCCESS_CRITERIA, *ROOM_CRITERIA)
    if isinstance(raw, str) and raw in SUCCESS_CRITERIA:
        return SUCCESS_CRITERIA[raw]
    if isinstance(raw, Mapping) and len(raw) == 1:
        ((name, settings),) = raw.items()
        if name in ROOM_CRITERIA:
            keys, factory = ROOM_CRITERIA[name]
            given = settings if isinstance(settings, Mapping) else {}
            if set(given) != set(keys):
                raise TreeValueError(
                    f"success criterion {name!r} needs exactly the settings "
                    f"{list(keys)}, got {list(given)}",
                    name=str(name),
                    source=path,
                    line=line,
                    choices=keys,
                )
            values = {}
            for key in keys:
                value = given[key]
                if isinstance(value, str):
                    value = substitute(value, args, source=path, line=line)
                if not isinstance(value, str) or not value:
                    raise TreeValueError(
                        f"success criterion {name!r}: {key} must be a surface "
                        f"name, got {value!r}",
                        name=str(name),
                        source=path,
                        line=line,
                    )
                values["source" if key == "from" else key] = value
            return factory(**values)
    raise TreeValueError(
        f"unknown success criterion {raw!r}",
        name=str(raw),
        source=path,
        line=line,
        choices=choices,
        fix="Write a criterion's name (held, placed) or {fetched: {to: S}} / "
        "{tidied: {from: S, to: S}}",
    )
