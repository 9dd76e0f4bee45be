"""Task tree files: read once, validated completely, before anything is built.

:func:`load_tree` reads a YAML tree file (``docs/trees.md`` describes the format),
expands its includes, substitutes its arguments, checks every node kind, key, skill
name, parameter, blackboard port and data flow, and returns a frozen
:class:`executive.trees.spec.TreeSpec`. Every problem is a
:class:`executive.errors.TreeError` (a :class:`common.errors.ConfigError`) with the
file, the line, the offending name and the valid choices.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from types import MappingProxyType
from typing import Any

from common.errors import ConfigError
from common.yaml_spec import line_of, load_yaml, parse_spec
from executive.errors import (
    EmptyCompositeError,
    IncludeCycleError,
    IncludeNotFoundError,
    SkillParamsError,
    TreeArgumentError,
    TreeError,
    TreeKeyError,
    TreePortError,
    TreeValueError,
    UnwrittenKeyError,
)
from executive.trees.args import (
    ARG_NAME_PATTERN,
    plain_scalar,
    substitute,
    substitute_deep,
)
from executive.trees.registry import SkillRegistry
from executive.trees.spec import (
    NAME_PATTERN,
    ArgValue,
    DecoratorKind,
    DecoratorSettings,
    DecoratorSpec,
    Location,
    NodeSpec,
    NoSettings,
    ParallelPolicyKind,
    ParallelSpec,
    RepeatSettings,
    RetrySettings,
    SelectorSpec,
    SequenceSpec,
    SkillSpec,
    TimeoutSettings,
    TreeSpec,
    iter_nodes,
)
from skills.keys import is_valid_key

__all__ = (
    "NODE_KINDS",
    "SUCCESS_CRITERIA",
    "TREE_KEYS",
    "load_tree",
    "validate_data_flow",
)

#: Top-level keys of a tree file.
TREE_KEYS: tuple[str, ...] = ("name", "description", "args", "success", "root")
#: What the referee checks after a run (``success:``; only the root file's counts).
SUCCESS_CRITERIA: tuple[str, ...] = ("held", "placed")

_COMPOSITES = ("sequence", "selector", "parallel")
_DECORATORS = tuple(kind.value for kind in DecoratorKind)

#: The key that says what a node is; exactly one per node.
NODE_KINDS: tuple[str, ...] = (*_COMPOSITES, *_DECORATORS, "skill", "include")

#: The keys each node kind allows (its kind key first).
_NODE_KEYS: Mapping[str, tuple[str, ...]] = MappingProxyType(
    {
        "sequence": ("sequence", "memory", "children"),
        "selector": ("selector", "memory", "children"),
        "parallel": ("parallel", "policy", "synchronise", "selected", "children"),
        **{kind: (kind, "name", "child") for kind in _DECORATORS},
        "skill": ("skill", "name", "params", "in", "out"),
        "include": ("include", "name", "args"),
    }
)

_SETTINGS: Mapping[DecoratorKind, type[DecoratorSettings]] = MappingProxyType(
    {
        DecoratorKind.RETRY: RetrySettings,
        DecoratorKind.TIMEOUT: TimeoutSettings,
        DecoratorKind.REPEAT: RepeatSettings,
        DecoratorKind.UNTIL_SUCCESS: NoSettings,
        DecoratorKind.INVERTER: NoSettings,
        DecoratorKind.FAILURE_IS_SUCCESS: NoSettings,
    }
)

#: Suffix for the 2nd, 3rd, ... sibling of one name ("retreat#2"), so node paths
#: stay unique; ``#`` cannot appear in a written name.
_DUPLICATE_SUFFIX = "#"


def load_tree(
    path: str | Path,
    *,
    registry: SkillRegistry,
    args: Mapping[str, ArgValue] | None = None,
    provided_keys: Iterable[str] = (),
) -> TreeSpec:
    """Read, expand and validate a task tree file.

    Args:
        path: the tree file.
        registry: the skills the tree may name.
        args: values for the tree's declared arguments (``--object mug``).
        provided_keys: blackboard keys the run writes before the first tick, so
            nodes may read them without a writer in the tree.

    Returns:
        The validated spec.

    Raises:
        common.errors.ConfigError: the file is missing, empty or not YAML.
        executive.errors.TreeError: any problem in the tree (see ``docs/trees.md``,
            "Validation"), with file, line, name and choices.
    """
    loader = _Loader(registry)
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
    writer exists in the tree (or the run provides the key).

    Args:
        spec: the tree.
        provided_keys: keys the run writes before the first tick.

    Raises:
        UnwrittenKeyError: a read key without a writer; lists the written keys.
    """
    nodes = list(iter_nodes(spec.root))
    written = set(provided_keys)
    for _, node in nodes:
        if isinstance(node, SkillSpec):
            written.update(node.outputs.values())
    for path, node in nodes:
        if isinstance(node, SkillSpec):
            for key in node.inputs.values():
                if key not in written:
                    raise UnwrittenKeyError(
                        key,
                        reader=path,
                        written=written,
                        source=node.where.source,
                        line=node.where.line,
                    )


@dataclasses.dataclass(frozen=True, slots=True, kw_only=True)
class _Scope:
    """What parsing one file needs: where it is, its arguments, the include chain."""

    source: Path
    args: Mapping[str, ArgValue]
    stack: tuple[Path, ...]


class _Loader:
    """Parses one tree file and its includes; collects the files it read."""

    def __init__(self, registry: SkillRegistry) -> None:
        self.registry = registry
        self.files: list[Path] = []

    # ------------------------------------------------------------ files

    def load_file(
        self,
        path: Path,
        given: dict[str, ArgValue],
        stack: tuple[Path, ...],
        site: tuple[Location, Any] | None,
    ) -> tuple[str, dict[str, ArgValue], NodeSpec, str]:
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
        _check_keys(data, TREE_KEYS, "task tree file", path)
        for key in ("name", "root"):
            if key not in data:
                raise TreeKeyError(
                    f"missing required key {key!r} in task tree file",
                    name=key,
                    source=path,
                    line=line_of(data, ()),
                    fix=f"Add {key}: at the top level",
                )
        name = _name(data["name"], None, path, line_of(data, ("name",)))
        declared = _declared_args(data.get("args"), path, line_of(data, ("args",)))
        bound = _bind_args(declared, given, path, data, site)
        scope = _Scope(source=path, args=bound, stack=(*stack, resolved))
        root = self.node(data["root"], scope, line_of(data, ("root",)))
        success = data.get("success", SUCCESS_CRITERIA[0])
        if success not in SUCCESS_CRITERIA:
            raise TreeValueError(
                f"unknown success criterion {success!r}",
                name=str(success),
                source=path,
                line=line_of(data, ("success",)),
                choices=SUCCESS_CRITERIA,
            )
        return name, bound, root, str(success)

    # ------------------------------------------------------------ nodes

    def node(self, raw: Any, scope: _Scope, line: int | None) -> NodeSpec:
        """Parse one node; ``line`` is used when ``raw`` carries none."""
        if not isinstance(raw, Mapping) or not raw:
            raise TreeValueError(
                f"a tree node must be a mapping with one node kind, got {raw!r}",
                source=scope.source,
                line=line,
                choices=NODE_KINDS,
            )
        line = line_of(raw, ()) or line
        kinds = [key for key in raw if key in NODE_KINDS]
        if not kinds:
            first = str(next(iter(raw)))
            raise TreeKeyError(
                f"unknown node kind {first!r}",
                name=first,
                source=scope.source,
                line=line,
                choices=NODE_KINDS,
                fix="Start the node with one of the node kinds",
            )
        if len(kinds) > 1:
            raise TreeKeyError(
                f"node has several kinds ({', '.join(kinds)})",
                name=kinds[1],
                source=scope.source,
                line=line_of(raw, (kinds[1],)),
                choices=NODE_KINDS,
                fix="Give each node exactly one kind; nest the others as children",
            )
        kind = kinds[0]
        _check_keys(raw, _NODE_KEYS[kind], f"{kind} node", scope.source)
        where = Location(source=scope.source, line=line)
        if kind in ("sequence", "selector"):
            return self.sequence_or_selector(kind, raw, scope, where)
        if kind == "parallel":
            return self.parallel(raw, scope, where)
        if kind == "skill":
            return self.skill(raw, scope, where)
        if kind == "include":
            return self.include(raw, scope, where)
        return self.decorator(DecoratorKind(kind), raw, scope, where)

    def sequence_or_selector(
        self, kind: str, raw: Mapping[str, Any], scope: _Scope, where: Location
    ) -> SequenceSpec | SelectorSpec:
        name = _name(_sub(raw[kind], scope, raw, kind), kind, scope.source, where.line)
        if "memory" not in raw:
            raise TreeKeyError(
                f"{kind} {name!r} needs an explicit memory: true or false",
                name="memory",
                source=scope.source,
                line=where.line,
                choices=("true", "false"),
                fix="memory: true resumes at the RUNNING child; memory: false "
                "re-ticks from the first child every tick",
            )
        memory = _bool(raw, "memory", scope)
        children = self.children(kind, name, raw, scope, where)
        if kind == "sequence":
            return SequenceSpec(
                name=name, memory=memory, children=children, where=where
            )
        return SelectorSpec(name=name, memory=memory, children=children, where=where)

    def parallel(
        self, raw: Mapping[str, Any], scope: _Scope, where: Location
    ) -> ParallelSpec:
        name = _name(
            _sub(raw["parallel"], scope, raw, "parallel"),
            "parallel",
            scope.source,
            where.line,
        )
        policies = tuple(p.value for p in ParallelPolicyKind)
        if "policy" not in raw:
            raise TreeKeyError(
                f"parallel {name!r} needs an explicit policy",
                name="policy",
                source=scope.source,
                line=where.line,
                choices=policies,
                fix="Add policy: (it fails as soon as any child fails)",
            )
        policy_raw = _sub(raw["policy"], scope, raw, "policy")
        if policy_raw not in policies:
            raise TreeValueError(
                f"unknown parallel policy {policy_raw!r}",
                name=str(policy_raw),
                source=scope.source,
                line=line_of(raw, ("policy",)),
                choices=policies,
            )
        policy = ParallelPolicyKind(policy_raw)
        if "synchronise" in raw and policy is ParallelPolicyKind.SUCCESS_ON_ONE:
            raise TreeKeyError(
                "synchronise does not apply to policy success_on_one",
                name="synchronise",
                source=scope.source,
                line=line_of(raw, ("synchronise",)),
                fix="Remove synchronise:",
            )
        # py_trees' default: children that succeeded wait for the others.
        synchronise = _bool(raw, "synchronise", scope) if "synchronise" in raw else True
        children = self.children("parallel", name, raw, scope, where)
        selected = self.selected(raw, policy, children, scope, where)
        return ParallelSpec(
            name=name,
            policy=policy,
            synchronise=synchronise,
            selected=selected,
            children=children,
            where=where,
        )

    def selected(
        self,
        raw: Mapping[str, Any],
        policy: ParallelPolicyKind,
        children: tuple[NodeSpec, ...],
        scope: _Scope,
        where: Location,
    ) -> tuple[str, ...]:
        names = tuple(child.name for child in children)
        if policy is not ParallelPolicyKind.SUCCESS_ON_SELECTED:
            if "selected" in raw:
                raise TreeKeyError(
                    f"selected applies only to policy success_on_selected, "
                    f"not {policy.value}",
                    name="selected",
                    source=scope.source,
                    line=line_of(raw, ("selected",)),
                    fix="Remove selected: or change the policy",
                )
            return ()
        value = raw.get("selected")
        if not isinstance(value, Sequence) or isinstance(value, str) or not value:
            raise TreeValueError(
                "policy success_on_selected needs selected: a list of child names",
                name="selected",
                source=scope.source,
                line=line_of(raw, ("selected",)) or where.line,
                choices=names,
            )
        selected: list[str] = []
        for index, raw_item in enumerate(value):
            item = _sub(raw_item, scope, value, index)
            if item not in names:
                raise TreeValueError(
                    f"selected names {item!r}, which is not a child of this parallel",
                    name=str(item),
                    source=scope.source,
                    line=line_of(value, (index,)),
                    choices=names,
                )
            selected.append(str(item))
        return tuple(selected)

    def children(
        self,
        kind: str,
        name: str,
        raw: Mapping[str, Any],
        scope: _Scope,
        where: Location,
    ) -> tuple[NodeSpec, ...]:
        value = raw.get("children")
        if value is None or (isinstance(value, Sequence) and not value):
            raise EmptyCompositeError(
                f"{kind} {name!r} has no children",
                name=name,
                source=scope.source,
                line=line_of(raw, ("children",)) or where.line,
                fix="Give it at least one child under children:",
            )
        if not isinstance(value, Sequence) or isinstance(value, str):
            raise TreeValueError(
                f"children of {kind} {name!r} must be a list of nodes",
                name="children",
                source=scope.source,
                line=line_of(raw, ("children",)),
            )
        parsed = [
            self.node(item, scope, line_of(value, (index,)))
            for index, item in enumerate(value)
        ]
        return _unique_names(parsed)

    def decorator(
        self,
        kind: DecoratorKind,
        raw: Mapping[str, Any],
        scope: _Scope,
        where: Location,
    ) -> DecoratorSpec:
        settings_raw = raw[kind.value]
        if settings_raw is None:
            settings_raw = {}
        if not isinstance(settings_raw, Mapping):
            raise TreeValueError(
                f"{kind.value} takes a mapping of settings, got {settings_raw!r}",
                name=kind.value,
                source=scope.source,
                line=where.line,
                choices=_field_names(_SETTINGS[kind]),
                fix=f"Write e.g. {kind.value}: {{...}}",
            )
        data = substitute_deep(
            settings_raw, scope.args, source=scope.source, line=where.line
        )
        what = f"{kind.value} settings"
        settings = _parse_fields(
            _SETTINGS[kind],
            data,
            error=TreeValueError,
            name=kind.value,
            what=what,
            scope=scope,
            line=where.line,
        )
        name = _name(
            _sub(raw.get("name"), scope, raw, "name"),
            kind.value,
            scope.source,
            line_of(raw, ("name",)),
        )
        if "child" not in raw:
            raise TreeKeyError(
                f"{kind.value} {name!r} needs a child",
                name="child",
                source=scope.source,
                line=where.line,
                fix="Add child: with the node it decorates",
            )
        child = self.node(raw["child"], scope, line_of(raw, ("child",)))
        return DecoratorSpec(
            name=name, kind=kind, settings=settings, child=child, where=where
        )

    def skill(
        self, raw: Mapping[str, Any], scope: _Scope, where: Location
    ) -> SkillSpec:
        skill_name = _sub(raw["skill"], scope, raw, "skill")
        if not isinstance(skill_name, str):
            raise TreeValueError(
                f"skill: takes a skill name, got {skill_name!r}",
                source=scope.source,
                line=where.line,
                choices=self.registry.names(),
            )
        cls = self.registry.get(
            skill_name, source=scope.source, line=line_of(raw, ("skill",))
        )
        name = _name(
            _sub(raw.get("name"), scope, raw, "name"),
            skill_name,
            scope.source,
            line_of(raw, ("name",)),
        )
        params_raw = raw.get("params")
        if params_raw is None:
            params_raw = {}
        params_line = line_of(raw, ("params",)) or where.line
        if not isinstance(params_raw, Mapping):
            raise SkillParamsError(
                f"params of skill {skill_name!r} must be a mapping, got {params_raw!r}",
                name="params",
                source=scope.source,
                line=params_line,
                choices=_field_names(cls.Params),
            )
        data = substitute_deep(
            params_raw, scope.args, source=scope.source, line=params_line
        )
        what = f"params of skill {skill_name!r}"
        params = _parse_fields(
            cls.Params,
            data,
            error=SkillParamsError,
            name=skill_name,
            what=what,
            scope=scope,
            line=params_line,
        )
        inputs = self.ports(raw, "in", cls.INPUTS, skill_name, scope)
        outputs = self.ports(raw, "out", cls.OUTPUTS, skill_name, scope)
        return SkillSpec(
            name=name,
            skill=skill_name,
            params=params,
            inputs=MappingProxyType(inputs),
            outputs=MappingProxyType(outputs),
            where=where,
        )

    def ports(
        self,
        raw: Mapping[str, Any],
        key: str,
        declared: Mapping[str, str],
        skill_name: str,
        scope: _Scope,
    ) -> dict[str, str]:
        direction = "input" if key == "in" else "output"
        ports = dict(declared)
        value = raw.get(key)
        if value is None:
            return ports
        if not isinstance(value, Mapping):
            raise TreeValueError(
                f"{key}: of skill {skill_name!r} must map {direction} ports to "
                f"blackboard keys, got {value!r}",
                name=key,
                source=scope.source,
                line=line_of(raw, (key,)),
                choices=tuple(declared),
            )
        for port, raw_target in value.items():
            line = line_of(value, (port,))
            if port not in declared:
                raise TreePortError(
                    f"skill {skill_name!r} has no {direction} port {port!r}",
                    name=str(port),
                    source=scope.source,
                    line=line,
                    choices=tuple(declared),
                    fix=f"Use one of its {direction} ports under {key}:",
                )
            target = _sub(raw_target, scope, value, port)
            if not isinstance(target, str) or not is_valid_key(target):
                raise TreeValueError(
                    f"invalid blackboard key {target!r} for {direction} port {port!r}",
                    name=str(target),
                    source=scope.source,
                    line=line,
                    fix="Use lower-case snake case, optionally with '/' namespaces",
                )
            ports[str(port)] = target
        return ports

    def include(
        self, raw: Mapping[str, Any], scope: _Scope, where: Location
    ) -> NodeSpec:
        rel = _sub(raw["include"], scope, raw, "include")
        if not isinstance(rel, str) or not rel:
            raise TreeValueError(
                f"include: takes a file name, got {rel!r}",
                name="include",
                source=scope.source,
                line=where.line,
            )
        target = scope.source.parent / rel
        if not target.is_file():
            folder = target.parent
            available = (
                sorted(
                    str(p.relative_to(scope.source.parent))
                    for p in folder.glob("*.yaml")
                )
                if folder.is_dir()
                else []
            )
            raise IncludeNotFoundError(
                target, available, source=scope.source, line=where.line
            )
        args_raw = raw.get("args")
        if args_raw is None:
            args_raw = {}
        if not isinstance(args_raw, Mapping):
            raise TreeValueError(
                f"args: of an include must be a mapping, got {args_raw!r}",
                name="args",
                source=scope.source,
                line=line_of(raw, ("args",)),
            )
        given: dict[str, ArgValue] = {}
        for arg, raw_value in args_raw.items():
            value = _sub(raw_value, scope, args_raw, arg)
            given[str(arg)] = _scalar_arg(
                value, str(arg), scope.source, line_of(args_raw, (arg,))
            )
        _, _, root, _ = self.load_file(target, given, scope.stack, (where, args_raw))
        if "name" in raw:
            name = _name(
                _sub(raw["name"], scope, raw, "name"),
                None,
                scope.source,
                line_of(raw, ("name",)),
            )
            root = dataclasses.replace(root, name=name)
        return root


# ------------------------------------------------------------------ helpers


def _check_keys(
    raw: Mapping[str, Any], allowed: Sequence[str], what: str, source: Path
) -> None:
    for key in raw:
        if key not in allowed:
            raise TreeKeyError(
                f"unknown key {key!r} in {what}",
                name=str(key),
                source=source,
                line=line_of(raw, (key,)),
                choices=allowed,
                fix="Remove it or correct its spelling",
            )


def _sub(value: Any, scope: _Scope, parent: Any, key: Any) -> Any:
    """Substitute arguments in one scalar value of ``parent[key]``."""
    if isinstance(value, str):
        return substitute(
            value, scope.args, source=scope.source, line=line_of(parent, (key,))
        )
    return plain_scalar(value)


def _name(value: Any, default: str | None, source: Path, line: int | None) -> str:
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


def _bool(raw: Mapping[str, Any], key: str, scope: _Scope) -> bool:
    value = _sub(raw[key], scope, raw, key)
    if not isinstance(value, bool):
        raise TreeValueError(
            f"{key} must be true or false, got {value!r}",
            name=key,
            source=scope.source,
            line=line_of(raw, (key,)),
            choices=("true", "false"),
        )
    return value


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


def _unique_names(children: list[NodeSpec]) -> tuple[NodeSpec, ...]:
    seen: dict[str, int] = {}
    unique: list[NodeSpec] = []
    for child in children:
        count = seen.get(child.name, 0) + 1
        seen[child.name] = count
        unique.append(
            child
            if count == 1
            else dataclasses.replace(
                child, name=f"{child.name}{_DUPLICATE_SUFFIX}{count}"
            )
        )
    return tuple(unique)


def _field_names(cls: type[Any]) -> tuple[str, ...]:
    return tuple(f.name for f in dataclasses.fields(cls))


def _parse_fields(
    cls: type[Any],
    data: Mapping[str, Any],
    *,
    error: type[TreeError],
    name: str,
    what: str,
    scope: _Scope,
    line: int | None,
) -> Any:
    """Validate a params/settings mapping into ``cls``; errors list every field."""
    fields = dataclasses.fields(cls)
    allowed = tuple(f.name for f in fields)
    for key in data:
        if key not in allowed:
            raise error(
                f"unknown key {key!r} in {what}",
                name=str(key),
                source=scope.source,
                line=line_of(data, (key,)) or line,
                choices=allowed,
                fix="Remove it or correct its spelling",
            )
    for field in fields:
        required = (
            field.default is dataclasses.MISSING
            and field.default_factory is dataclasses.MISSING
        )
        if required and field.name not in data:
            raise error(
                f"missing required key {field.name!r} in {what}",
                name=field.name,
                source=scope.source,
                line=line,
                choices=allowed,
                fix=f"Add {field.name}:",
            )
    try:
        return parse_spec(cls, data, source=scope.source, what=what)
    except ConfigError as exc:
        raise error(
            f"{what}: {exc.problem}",
            name=name,
            source=scope.source,
            line=exc.line if exc.line is not None else line,
            choices=exc.choices,
            fix=exc.fix,
        ) from exc
