"""Skill name -> skill class: how a tree file's ``skill:`` finds its behaviour."""

from __future__ import annotations

import re
from collections.abc import Iterator, Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any

from executive.errors import DuplicateSkillError, TreeValueError, UnknownSkillError
from skills.skill import Skill

__all__ = ("SKILL_NAME_PATTERN", "SkillRegistry", "default_registry")

#: What a registered skill name looks like (snake case, as in tree files).
SKILL_NAME_PATTERN = r"[a-z][a-z0-9_]*"

SkillClass = type[Skill[Any]]


class SkillRegistry:
    """An immutable mapping from skill names to :class:`skills.skill.Skill` classes.

    Build one from a mapping, or extend one with :meth:`with_skills`; there is no
    module-level registry to mutate.

    Args:
        skills: name -> class.

    Raises:
        TreeValueError: a name is not snake case.
        TypeError: a value is not a ``Skill`` subclass.
    """

    def __init__(self, skills: Mapping[str, SkillClass] | None = None) -> None:
        checked: dict[str, SkillClass] = {}
        for name, cls in (skills or {}).items():
            if re.fullmatch(SKILL_NAME_PATTERN, name) is None:
                raise TreeValueError(
                    f"invalid skill name {name!r}",
                    name=name,
                    fix="Register skills under snake-case names",
                )
            if not (isinstance(cls, type) and issubclass(cls, Skill)):
                raise TypeError(f"skill {name!r} is not a Skill subclass: {cls!r}")
            checked[name] = cls
        self._skills: Mapping[str, SkillClass] = MappingProxyType(checked)

    def with_skills(self, skills: Mapping[str, SkillClass]) -> SkillRegistry:
        """Return a new registry with ``skills`` added.

        Args:
            skills: name -> class, none of them registered yet.

        Returns:
            The extended registry; ``self`` is unchanged.

        Raises:
            DuplicateSkillError: a name is already registered.
        """
        for name in skills:
            if name in self._skills:
                raise DuplicateSkillError(name)
        return SkillRegistry({**self._skills, **skills})

    def get(
        self, name: str, *, source: str | Path | None = None, line: int | None = None
    ) -> SkillClass:
        """Look up a skill class.

        Args:
            name: the skill name.
            source: the tree file the name came from, for the error.
            line: its line.

        Returns:
            The class.

        Raises:
            UnknownSkillError: ``name`` is not registered; lists the names that are.
        """
        try:
            return self._skills[name]
        except KeyError:
            raise UnknownSkillError(
                name, self.names(), source=source, line=line
            ) from None

    def names(self) -> tuple[str, ...]:
        """Return the registered names, sorted."""
        return tuple(sorted(self._skills))

    def __contains__(self, name: object) -> bool:
        return name in self._skills

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def __len__(self) -> int:
        return len(self._skills)

    def __repr__(self) -> str:
        return f"SkillRegistry({', '.join(self.names())})"


def default_registry() -> SkillRegistry:
    """Return the registry of every skill Lucy ships.

    Returns:
        A new registry: detect, align, plan_grasp, pregrasp, grasp, retreat,
        place_target, place_on, place, move_to, hold_steady and the condition
        object_held.
    """
    from skills.align import Align
    from skills.detect import Detect
    from skills.grasp import Grasp
    from skills.move_to import MoveTo
    from skills.object_held import HoldSteady, ObjectHeld
    from skills.place import Place
    from skills.place_on import PlaceOn
    from skills.place_target import PlaceTarget
    from skills.plan_grasp import PlanGrasp
    from skills.pregrasp import Pregrasp
    from skills.retreat import Retreat

    return SkillRegistry(
        {
            "detect": Detect,
            "align": Align,
            "plan_grasp": PlanGrasp,
            "pregrasp": Pregrasp,
            "grasp": Grasp,
            "retreat": Retreat,
            "object_held": ObjectHeld,
            "hold_steady": HoldSteady,
            "place_target": PlaceTarget,
            "place_on": PlaceOn,
            "place": Place,
            "move_to": MoveTo,
        }
    )
