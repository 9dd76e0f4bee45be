"""Frozen specs of a task tree, as :func:`~executive.trees.loader.load_tree` gives.

A spec is the validated, include-expanded, argument-substituted tree: every skill
name is registered, every ``params:`` mapping is already the skill's ``Params``
instance, and every node remembers the file and line it came from. Building
(:func:`executive.trees.builder.build_tree`) turns a spec into py_trees behaviours and
cannot fail on user input.
"""

from __future__ import annotations

import enum
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

from pydantic import Field

from common.yaml_spec import SPEC_CONFIG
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

#: What a node name looks like: no ``/`` (it separates node paths), no spaces.
NAME_PATTERN = r"[A-Za-z0-9_][A-Za-z0-9_.\-]*"

#: A tree argument's value: a YAML scalar.
ArgValue = str | int | float | bool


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


class ParallelPolicyKind(enum.StrEnum):
    """When a ``parallel`` succeeds (it fails as soon as any child fails)."""

    #: Every child has succeeded.
    SUCCESS_ON_ALL = "success_on_all"
    #: One child has succeeded (the others are then stopped).
    SUCCESS_ON_ONE = "success_on_one"
    #: The children named in ``selected`` have succeeded.
    SUCCESS_ON_SELECTED = "success_on_selected"


class DecoratorKind(enum.StrEnum):
    """The decorators a tree file may use (``docs/trees.md`` gives their tables)."""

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
class RetrySettings:
    """``retry: {attempts: N}``.

    Attributes:
        attempts: runs of the child in all, the first included (>= 1).
    """

    __pydantic_config__ = SPEC_CONFIG

    attempts: Annotated[int, Field(ge=1)]


@dataclass(frozen=True, slots=True, kw_only=True)
class TimeoutSettings:
    """``timeout: {duration_s: T}``.

    Attributes:
        duration_s: sim time the child may stay RUNNING after entry [s] (> 0).
    """

    __pydantic_config__ = SPEC_CONFIG

    duration_s: Annotated[float, Field(gt=0.0)]


@dataclass(frozen=True, slots=True, kw_only=True)
class RepeatSettings:
    """``repeat: {times: N}``.

    Attributes:
        times: successes of the child needed (>= 1).
    """

    __pydantic_config__ = SPEC_CONFIG

    times: Annotated[int, Field(ge=1)]


@dataclass(frozen=True, slots=True, kw_only=True)
class NoSettings:
    """The settings of a decorator that takes none (``inverter: {}``)."""

    __pydantic_config__ = SPEC_CONFIG


DecoratorSettings = RetrySettings | TimeoutSettings | RepeatSettings | NoSettings


@dataclass(frozen=True, slots=True, kw_only=True)
class SkillSpec:
    """A skill leaf.

    Attributes:
        name: the node name.
        skill: the registered skill name.
        params: the skill's validated ``Params`` instance.
        inputs: every input port -> blackboard key (defaults applied).
        outputs: every output port -> blackboard key (defaults applied).
        where: file and line.
    """

    name: str
    skill: str
    params: Any
    inputs: Mapping[str, str]
    outputs: Mapping[str, str]
    where: Location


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

    name: str
    memory: bool
    children: tuple[NodeSpec, ...]
    where: Location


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

    name: str
    memory: bool
    children: tuple[NodeSpec, ...]
    where: Location


@dataclass(frozen=True, slots=True, kw_only=True)
class ParallelSpec:
    """A ``parallel``: every child each tick.

    Attributes:
        name: the node name.
        policy: when it succeeds.
        synchronise: skip children that already succeeded until the policy is met
            (``success_on_all`` / ``success_on_selected`` only).
        selected: names of the children ``success_on_selected`` waits for.
        children: at least one.
        where: file and line.
    """

    name: str
    policy: ParallelPolicyKind
    synchronise: bool
    selected: tuple[str, ...]
    children: tuple[NodeSpec, ...]
    where: Location


@dataclass(frozen=True, slots=True, kw_only=True)
class DecoratorSpec:
    """A decorator around one child.

    Attributes:
        name: the node name.
        kind: which decorator.
        settings: its settings (the type matches ``kind``).
        child: the decorated node.
        where: file and line.
    """

    name: str
    kind: DecoratorKind
    settings: DecoratorSettings
    child: NodeSpec
    where: Location


NodeSpec = SkillSpec | SequenceSpec | SelectorSpec | ParallelSpec | DecoratorSpec


@dataclass(frozen=True, slots=True, kw_only=True)
class TreeSpec:
    """A whole task tree file, validated.

    Attributes:
        name: the tree's name (``name:``).
        source: the root file.
        args: the arguments the tree was loaded with, defaults applied.
        root: the root node.
        files: every file read, the root first, then includes in order.
        success: what the referee checks after a run: ``held`` (the object stays
            in the gripper) or ``placed`` (it stands where it was put).
    """

    name: str
    source: Path
    args: Mapping[str, ArgValue]
    root: NodeSpec
    files: tuple[Path, ...]
    success: str = "held"


def children_of(spec: NodeSpec) -> tuple[NodeSpec, ...]:
    """Return a node's children (a decorator has one, a skill none).

    Args:
        spec: any node spec.
    """
    if isinstance(spec, DecoratorSpec):
        return (spec.child,)
    if isinstance(spec, SkillSpec):
        return ()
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
