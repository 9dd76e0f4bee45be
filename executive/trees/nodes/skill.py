"""``skill: SKILL``: a leaf, the registered skill ``SKILL`` with typed params.

``params:`` is validated into the skill's frozen ``Params`` dataclass; ``in:`` and
``out:`` map the skill's declared ports to blackboard keys (the defaults are the
skill's ``INPUTS`` / ``OUTPUTS``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, ClassVar

from py_trees.behaviour import Behaviour

from common.yaml_spec import line_of
from executive.errors import SkillParamsError, TreePortError, TreeValueError
from executive.trees.nodes.context import ParseContext
from executive.trees.nodes.kind import BuildContext, Location, NodeKind, NodeSpec
from skills.keys import is_valid_key

__all__ = ("SkillKind", "SkillSpec")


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
        optional_inputs: the keys of the inputs the skill can do without.
    """

    kind: ClassVar[str] = "skill"

    name: str
    skill: str
    params: Any
    inputs: Mapping[str, str]
    outputs: Mapping[str, str]
    where: Location
    optional_inputs: frozenset[str] = frozenset()

    @property
    def children(self) -> tuple[NodeSpec, ...]:
        """None: a leaf."""
        return ()


class SkillKind(NodeKind[SkillSpec]):
    """``skill: SKILL`` with ``name:``, ``params:``, ``in:`` and ``out:``."""

    name = SkillSpec.kind
    keys = ("skill", "name", "params", "in", "out")
    spec_type = SkillSpec

    def parse(self, raw: Mapping[str, Any], ctx: ParseContext) -> SkillSpec:
        """Parse a skill leaf (see :meth:`NodeKind.parse`)."""
        skill = ctx.scalar(raw, "skill")
        if not isinstance(skill, str):
            raise TreeValueError(
                f"skill: takes a skill name, got {skill!r}",
                source=ctx.source,
                line=ctx.where.line,
                choices=ctx.skills.names(),
            )
        cls = ctx.skills.get(skill, source=ctx.source, line=line_of(raw, ("skill",)))
        name = ctx.name(raw, "name", default=skill)
        params_raw = raw.get("params")
        if params_raw is None:
            params_raw = {}
        params_line = line_of(raw, ("params",)) or ctx.where.line
        what = f"params of skill {skill!r}"
        if not isinstance(params_raw, Mapping):
            raise SkillParamsError(
                f"{what} must be a mapping, got {params_raw!r}",
                name="params",
                source=ctx.source,
                line=params_line,
                choices=tuple(f.name for f in dataclasses.fields(cls.Params)),
            )
        params = ctx.fields(
            cls.Params,
            ctx.substituted(params_raw, line=params_line),
            error=SkillParamsError,
            name=skill,
            what=what,
            line=params_line,
        )
        inputs = _ports(raw, ctx, "in", cls.INPUTS, skill)
        optional: frozenset[str] = getattr(cls, "OPTIONAL_INPUTS", frozenset())
        return SkillSpec(
            name=name,
            skill=skill,
            params=params,
            inputs=MappingProxyType(inputs),
            outputs=MappingProxyType(_ports(raw, ctx, "out", cls.OUTPUTS, skill)),
            where=ctx.where,
            optional_inputs=frozenset(
                k for port, k in inputs.items() if port in optional
            ),
        )

    def build(self, spec: SkillSpec, builder: BuildContext) -> Behaviour:
        """Build the registered skill's behaviour (see :meth:`NodeKind.build`).

        Raises:
            executive.errors.UnknownSkillError: the builder's skills lack it (only
                when they differ from the loader's).
        """
        cls = builder.skills.get(
            spec.skill, source=spec.where.source, line=spec.where.line
        )
        return cls(
            name=spec.name,
            params=spec.params,
            inputs=spec.inputs,
            outputs=spec.outputs,
        )


def _ports(
    raw: Mapping[str, Any],
    ctx: ParseContext,
    key: str,
    declared: Mapping[str, str],
    skill: str,
) -> dict[str, str]:
    direction = "input" if key == "in" else "output"
    ports = dict(declared)
    value = raw.get(key)
    if value is None:
        return ports
    if not isinstance(value, Mapping):
        raise TreeValueError(
            f"{key}: of skill {skill!r} must map {direction} ports to "
            f"blackboard keys, got {value!r}",
            name=key,
            source=ctx.source,
            line=line_of(raw, (key,)),
            choices=tuple(declared),
        )
    for port in value:
        line = line_of(value, (port,))
        if port not in declared:
            raise TreePortError(
                f"skill {skill!r} has no {direction} port {port!r}",
                name=str(port),
                source=ctx.source,
                line=line,
                choices=tuple(declared),
                fix=f"Use one of its {direction} ports under {key}:",
            )
        target = ctx.scalar(value, port)
        if not isinstance(target, str) or not is_valid_key(target):
            raise TreeValueError(
                f"invalid blackboard key {target!r} for {direction} port {port!r}",
                name=str(target),
                source=ctx.source,
                line=line,
                fix="Use lower-case snake case, optionally with '/' namespaces",
            )
        ports[str(port)] = target
    return ports
