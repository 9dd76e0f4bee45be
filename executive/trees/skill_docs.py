"""What each registered skill takes: its parameters, types, defaults and units.

The facts come from the code, never from a second list: the fields of each skill's
``Params`` dataclass (name, type, default) and the ``Attributes:`` section of its
docstring (the description, with the unit in brackets, e.g. ``[m]``). ``lucy
skills`` prints them; docs/skills.md describes the skills in prose.
"""

from __future__ import annotations

import dataclasses
import inspect
import re
import typing
from dataclasses import dataclass

from executive.trees.registry import SkillRegistry

__all__ = ("ParamDoc", "SkillDoc", "skill_docs")

_UNIT = re.compile(r"\[([^\]]+)\]")


@dataclass(frozen=True, slots=True, kw_only=True)
class ParamDoc:
    """One parameter of a skill.

    Attributes:
        name: the key in a tree's ``params:``.
        type: its type, as written in the code.
        default: its default (``None`` shown as ``null``), or ``required``.
        unit: the unit from the docstring's brackets (``m``, ``s``, ``N``), or "".
        description: the docstring's description.
    """

    name: str
    type: str
    default: str
    unit: str
    description: str


@dataclass(frozen=True, slots=True, kw_only=True)
class SkillDoc:
    """One registered skill.

    Attributes:
        name: the name trees use (``skill: NAME``).
        summary: the first line of the skill class's docstring.
        inputs: input ports -> default blackboard keys.
        outputs: output ports -> default blackboard keys.
        params: its parameters, in the order of the dataclass.
    """

    name: str
    summary: str
    inputs: tuple[tuple[str, str], ...]
    outputs: tuple[tuple[str, str], ...]
    params: tuple[ParamDoc, ...]


def _attribute_docs(cls: type) -> dict[str, str]:
    """``name: description`` from a Google-style ``Attributes:`` section."""
    doc = inspect.getdoc(cls) or ""
    match = re.search(r"^Attributes:\n(.*?)(?:\n\S|\Z)", doc, re.S | re.M)
    if match is None:
        return {}
    entries: dict[str, str] = {}
    current: list[str] = []
    for line in match.group(1).splitlines():
        head = re.match(r"^    ([\w, ]+):\s*(.*)$", line)
        if head is not None:
            current = [n.strip() for n in head.group(1).split(",")]
            for name in current:
                entries[name] = head.group(2).strip()
        elif line.strip() and current:
            for name in current:
                entries[name] += " " + line.strip()
    return entries


def _type_name(tp: object) -> str:
    text = getattr(tp, "__name__", None) if not typing.get_args(tp) else None
    return text or str(tp).replace("typing.", "")


def skill_docs(registry: SkillRegistry) -> tuple[SkillDoc, ...]:
    """Describe every skill of a registry.

    Args:
        registry: the skills (e.g. ``default_registry()``).

    Returns:
        One description per skill, sorted by name.
    """
    docs = []
    for name in registry.names():
        cls = registry.get(name)
        params_cls = cls.Params
        described = _attribute_docs(params_cls)
        hints = typing.get_type_hints(params_cls)
        params = []
        for field in dataclasses.fields(params_cls):
            if field.default is not dataclasses.MISSING:
                default = "null" if field.default is None else repr(field.default)
            elif field.default_factory is not dataclasses.MISSING:
                default = repr(field.default_factory())
            else:
                default = "required"
            text = described.get(field.name, "")
            unit = _UNIT.search(text)
            params.append(
                ParamDoc(
                    name=field.name,
                    type=_type_name(hints.get(field.name, field.type)),
                    default=default,
                    unit=unit.group(1) if unit else "",
                    description=text,
                )
            )
        summary = (inspect.getdoc(cls) or "").splitlines()[:1]
        docs.append(
            SkillDoc(
                name=name,
                summary=summary[0] if summary else "",
                inputs=tuple(cls.INPUTS.items()),
                outputs=tuple(cls.OUTPUTS.items()),
                params=tuple(params),
            )
        )
    return tuple(docs)
