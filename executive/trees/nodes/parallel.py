"""``parallel: NAME``: every child every tick (py_trees ``Parallel``).

It fails as soon as any child fails; ``policy:`` says when it succeeds.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import ParallelPolicy

from common.yaml_spec import line_of
from executive.errors import TreeKeyError, TreeValueError
from executive.trees.nodes.context import ParseContext
from executive.trees.nodes.kind import BuildContext, Location, NodeKind, NodeSpec

__all__ = ("ParallelKind", "ParallelPolicyKind", "ParallelSpec")


class ParallelPolicyKind(enum.StrEnum):
    """When a ``parallel`` succeeds (it fails as soon as any child fails)."""

    #: Every child has succeeded.
    SUCCESS_ON_ALL = "success_on_all"
    #: One child has succeeded (the others are then stopped).
    SUCCESS_ON_ONE = "success_on_one"
    #: The children named in ``selected`` have succeeded.
    SUCCESS_ON_SELECTED = "success_on_selected"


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

    kind: ClassVar[str] = "parallel"

    name: str
    policy: ParallelPolicyKind
    synchronise: bool
    selected: tuple[str, ...]
    children: tuple[NodeSpec, ...]
    where: Location


class ParallelKind(NodeKind[ParallelSpec]):
    """``parallel: NAME``: ``policy:`` (required), ``synchronise:``, ``selected:``."""

    name = ParallelSpec.kind
    keys = ("parallel", "policy", "synchronise", "selected", "children")
    spec_type = ParallelSpec

    def parse(self, raw: Mapping[str, Any], ctx: ParseContext) -> ParallelSpec:
        """Parse a parallel (see :meth:`NodeKind.parse`)."""
        name = ctx.name(raw, self.name, default=self.name, line=ctx.where.line)
        policy = _policy_kind(raw, ctx, name)
        if "synchronise" in raw and policy is ParallelPolicyKind.SUCCESS_ON_ONE:
            raise TreeKeyError(
                "synchronise does not apply to policy success_on_one",
                name="synchronise",
                source=ctx.source,
                line=line_of(raw, ("synchronise",)),
                fix="Remove synchronise:",
            )
        # py_trees' default: children that succeeded wait for the others.
        synchronise = ctx.flag(raw, "synchronise") if "synchronise" in raw else True
        children = ctx.children(raw, kind=self.name, name=name)
        return ParallelSpec(
            name=name,
            policy=policy,
            synchronise=synchronise,
            selected=_selected(raw, ctx, policy, children),
            children=children,
            where=ctx.where,
        )

    def build(self, spec: ParallelSpec, builder: BuildContext) -> Behaviour:
        """Build a py_trees ``Parallel`` (see :meth:`NodeKind.build`)."""
        children = [builder.build(child) for child in spec.children]
        return py_trees.composites.Parallel(
            name=spec.name, policy=_policy(spec, children), children=children
        )


def _policy_kind(
    raw: Mapping[str, Any], ctx: ParseContext, name: str
) -> ParallelPolicyKind:
    policies = tuple(p.value for p in ParallelPolicyKind)
    if "policy" not in raw:
        raise TreeKeyError(
            f"parallel {name!r} needs an explicit policy",
            name="policy",
            source=ctx.source,
            line=ctx.where.line,
            choices=policies,
            fix="Add policy: (it fails as soon as any child fails)",
        )
    policy = ctx.scalar(raw, "policy")
    if policy not in policies:
        raise TreeValueError(
            f"unknown parallel policy {policy!r}",
            name=str(policy),
            source=ctx.source,
            line=line_of(raw, ("policy",)),
            choices=policies,
        )
    return ParallelPolicyKind(policy)


def _selected(
    raw: Mapping[str, Any],
    ctx: ParseContext,
    policy: ParallelPolicyKind,
    children: tuple[NodeSpec, ...],
) -> tuple[str, ...]:
    names = tuple(child.name for child in children)
    if policy is not ParallelPolicyKind.SUCCESS_ON_SELECTED:
        if "selected" in raw:
            raise TreeKeyError(
                f"selected applies only to policy success_on_selected, "
                f"not {policy.value}",
                name="selected",
                source=ctx.source,
                line=line_of(raw, ("selected",)),
                fix="Remove selected: or change the policy",
            )
        return ()
    value = raw.get("selected")
    if not isinstance(value, Sequence) or isinstance(value, str) or not value:
        raise TreeValueError(
            "policy success_on_selected needs selected: a list of child names",
            name="selected",
            source=ctx.source,
            line=line_of(raw, ("selected",)) or ctx.where.line,
            choices=names,
        )
    selected: list[str] = []
    for index in range(len(value)):
        item = ctx.scalar(value, index)
        if item not in names:
            raise TreeValueError(
                f"selected names {item!r}, which is not a child of this parallel",
                name=str(item),
                source=ctx.source,
                line=line_of(value, (index,)),
                choices=names,
            )
        selected.append(str(item))
    return tuple(selected)


def _policy(spec: ParallelSpec, children: list[Behaviour]) -> ParallelPolicy.Base:
    if spec.policy is ParallelPolicyKind.SUCCESS_ON_ONE:
        return ParallelPolicy.SuccessOnOne()
    if spec.policy is ParallelPolicyKind.SUCCESS_ON_ALL:
        return ParallelPolicy.SuccessOnAll(synchronise=spec.synchronise)
    chosen = [c for c in children if c.name in spec.selected]
    return ParallelPolicy.SuccessOnSelected(
        children=chosen, synchronise=spec.synchronise
    )
