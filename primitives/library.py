"""PrimitiveLibrary: which primitive a skill uses, chosen by context; many-to-many.

The library file (``configs/primitives/library.yaml``) names the primitive files and,
per skill, an ordered list of rules. The first rule whose ``when`` conditions all
hold for the context is chosen; a rule without ``when`` always holds, so it belongs
last. One primitive may serve several skills (grasp and place), and a skill may
choose among several primitives (by surface height, object size, ...)::

    schema_version: 1
    primitives:
      grasp_dining: {file: grasp_dining.yaml, description: "..."}
      grasp_coffee: {file: grasp_coffee.yaml}
    skills:
      grasp:
        - {primitive: grasp_coffee, when: {surface: low}}
        - {primitive: grasp_dining}

A condition is a range ``{min: a, max: b}`` (``min <= value < max``; either bound
may be left out) on a number of :class:`PrimitiveContext`, or the surface class
(``surface: low`` or ``high``: the robot file's ``low_surface_below_m`` decides,
the one place that threshold is written). A rule testing a field that the context
leaves unset does not hold.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any, Literal

from common.paths import configs_dir
from common.yaml_spec import SPEC_CONFIG, line_of
from primitives._versioned_file import load_versioned
from primitives.dmp import DMP
from primitives.errors import (
    LibraryError,
    NoMatchingPrimitiveError,
    UnknownNameError,
)
from primitives.primitive_file import load_primitive

__all__ = (
    "CONTEXT_FIELDS",
    "LIBRARY_SCHEMA_VERSION",
    "PrimitiveChoice",
    "PrimitiveContext",
    "PrimitiveLibrary",
    "SelectionRule",
    "default_library_path",
)

#: The library-file schema this Lucy reads.
LIBRARY_SCHEMA_VERSION: int = 1


@dataclass(frozen=True, slots=True, kw_only=True)
class PrimitiveContext:
    """What a skill knows when it asks for a primitive; unset fields are ``None``.

    Attributes:
        surface: the surface class, ``high`` or ``low``.
        surface_height_m: height of the table top above the floor [m].
        object_height_m: vertical extent of the object [m].
        object_size_m: largest extent of the object's bounding box [m].
    """

    surface: SurfaceClass | None = None
    surface_height_m: float | None = None
    object_height_m: float | None = None
    object_size_m: float | None = None


#: The surface classes (a categorical condition).
SurfaceClass = Literal["high", "low"]

#: The context fields a rule may test.
CONTEXT_FIELDS: tuple[str, ...] = tuple(
    f.name for f in dataclasses.fields(PrimitiveContext)
)
#: The numeric ones (tested with ranges).
_RANGE_FIELDS: tuple[str, ...] = tuple(f for f in CONTEXT_FIELDS if f != "surface")


@dataclass(frozen=True, slots=True, kw_only=True)
class _RangeSpec:
    __pydantic_config__ = SPEC_CONFIG
    min: float | None = None
    max: float | None = None


@dataclass(frozen=True, slots=True, kw_only=True)
class _WhenSpec:
    __pydantic_config__ = SPEC_CONFIG
    surface: SurfaceClass | None = None
    surface_height_m: _RangeSpec | None = None
    object_height_m: _RangeSpec | None = None
    object_size_m: _RangeSpec | None = None


@dataclass(frozen=True, slots=True, kw_only=True)
class _RuleSpec:
    __pydantic_config__ = SPEC_CONFIG
    primitive: str
    when: _WhenSpec | None = None
    note: str = ""


@dataclass(frozen=True, slots=True, kw_only=True)
class _EntrySpec:
    __pydantic_config__ = SPEC_CONFIG
    file: str
    description: str = ""


@dataclass(frozen=True, slots=True, kw_only=True)
class _LibrarySpec:
    __pydantic_config__ = SPEC_CONFIG
    schema_version: int
    primitives: dict[str, _EntrySpec]
    skills: dict[str, tuple[_RuleSpec, ...]]


@dataclass(frozen=True, slots=True, kw_only=True)
class SelectionRule:
    """One rule of a skill: a primitive and the ranges the context must fall in.

    Attributes:
        primitive: the primitive's name.
        conditions: context field -> ``(min, max)``, ``min <= value < max``,
            ``None`` for an open bound.
        surface: the surface class the rule asks for, or ``None``.
        line: the rule's line in the library file.
    """

    primitive: str
    conditions: Mapping[str, tuple[float | None, float | None]]
    surface: SurfaceClass | None = None
    line: int | None = None

    def matches(self, context: PrimitiveContext) -> bool:
        """Whether every condition holds (an unset context field never holds)."""
        if self.surface is not None and context.surface != self.surface:
            return False
        for name, (low, high) in self.conditions.items():
            value = getattr(context, name)
            if value is None:
                return False
            if (low is not None and value < low) or (
                high is not None and value >= high
            ):
                return False
        return True

    def describe(self) -> str:
        """A one-line description, e.g. ``grasp_coffee if surface_height_m < 0.55``."""
        if not self.conditions and self.surface is None:
            return f"{self.primitive} (always)"
        parts = [] if self.surface is None else [f"surface is {self.surface}"]
        for name, (low, high) in self.conditions.items():
            if low is not None and high is not None:
                parts.append(f"{low} <= {name} < {high}")
            elif low is not None:
                parts.append(f"{name} >= {low}")
            else:
                parts.append(f"{name} < {high}")
        return f"{self.primitive} if {' and '.join(parts)}"


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class PrimitiveChoice:
    """The primitive chosen for a skill.

    Attributes:
        name: the primitive's name in the library.
        dmp: the primitive.
        skill: the skill it was chosen for.
        rule: index of the rule that chose it (0-based).
    """

    name: str
    dmp: DMP
    skill: str
    rule: int


def default_library_path() -> Path:
    """Return ``configs/primitives/library.yaml`` of the checkout."""
    return configs_dir() / "primitives" / "library.yaml"


class PrimitiveLibrary:
    """The loaded, validated library: primitives by name, rules by skill.

    Build it with :meth:`load`. It does not change after loading.
    """

    def __init__(
        self,
        *,
        primitives: Mapping[str, DMP],
        rules: Mapping[str, tuple[SelectionRule, ...]],
        source: str | None = None,
        descriptions: Mapping[str, str] | None = None,
        skill_lines: Mapping[str, int | None] | None = None,
    ) -> None:
        """Assemble a library from loaded parts (use :meth:`load` for files).

        Raises:
            LibraryError: a rule names a primitive that is not given.
        """
        self._primitives = MappingProxyType(dict(primitives))
        self._rules = MappingProxyType(dict(rules))
        self._source = source
        self._descriptions = MappingProxyType(dict(descriptions or {}))
        self._skill_lines = dict(skill_lines or {})
        for skill, skill_rules in self._rules.items():
            for rule in skill_rules:
                if rule.primitive not in self._primitives:
                    raise LibraryError(
                        f"skill {skill!r} uses unknown primitive {rule.primitive!r}",
                        source=source,
                        line=rule.line,
                        choices=sorted(self._primitives),
                        fix="Name a primitive listed under `primitives:`",
                    )

    @classmethod
    def load(cls, path: str | Path | None = None) -> PrimitiveLibrary:
        """Read the library file and every primitive file it names, and validate.

        Args:
            path: the library file (default :func:`default_library_path`).
                Primitive ``file`` entries are relative to its directory.

        Returns:
            The library.

        Raises:
            LibraryError: bad YAML, unknown keys, an unknown primitive name in a
                rule, an empty skill, a rule that can never be chosen, a bad range
                or a missing primitive file (each with file and line).
            UnsupportedSchemaError: another schema version.
            PrimitiveFileError: a primitive file is invalid.
        """
        path = Path(path) if path is not None else default_library_path()
        spec, data = load_versioned(
            path,
            _LibrarySpec,
            what="primitive library",
            schema_version=LIBRARY_SCHEMA_VERSION,
            error=LibraryError,
            not_a_mapping="a primitive library must be a mapping with primitives: and "
            "skills:",
        )

        primitives: dict[str, DMP] = {}
        for name, entry in spec.primitives.items():
            file = path.parent / entry.file
            line = line_of(data, ("primitives", name))
            if not file.is_file():
                raise LibraryError(
                    f"primitive {name!r}: file {entry.file!r} not found in "
                    f"{path.parent}",
                    source=path,
                    line=line,
                    fix="Learn it with `lucy primitive learn DEMO.csv --out "
                    f"{file}` or correct the path",
                )
            primitives[name] = load_primitive(file)
        rules: dict[str, tuple[SelectionRule, ...]] = {}
        for skill, rule_specs in spec.skills.items():
            skill_line = line_of(data, ("skills", skill))
            if not rule_specs:
                raise LibraryError(
                    f"skill {skill!r} has no rules",
                    source=path,
                    line=skill_line,
                    fix="List at least one rule: - {primitive: NAME}",
                )
            built = []
            for index, rule_spec in enumerate(rule_specs):
                loc = ("skills", skill, index)
                built.append(_build_rule(rule_spec, data, loc, path))
            for index, rule in enumerate(built[:-1]):
                if not rule.conditions and rule.surface is None:
                    raise LibraryError(
                        f"skill {skill!r}: rule {index + 2} can never be chosen, rule "
                        f"{index + 1} has no `when` and always holds",
                        source=path,
                        line=built[index + 1].line,
                        fix="Move the rule without `when` to the end of the list",
                    )
            rules[skill] = tuple(built)
        return cls(
            primitives=primitives,
            rules=rules,
            source=str(path),
            descriptions={n: e.description for n, e in spec.primitives.items()},
            skill_lines={s: line_of(data, ("skills", s)) for s in spec.skills},
        )

    # ---------------------------------------------------------------- queries
    @property
    def source(self) -> str | None:
        """The library file it was loaded from."""
        return self._source

    @property
    def names(self) -> tuple[str, ...]:
        """The primitive names."""
        return tuple(self._primitives)

    @property
    def skills(self) -> tuple[str, ...]:
        """The skill names that have rules."""
        return tuple(self._rules)

    def description(self, name: str) -> str:
        """The description of a primitive ("" when none)."""
        self.primitive(name)
        return self._descriptions.get(name, "")

    def rules(self, skill: str) -> tuple[SelectionRule, ...]:
        """The rules of ``skill``, in order.

        Raises:
            UnknownNameError: ``skill`` has no rules in the library.
        """
        if skill not in self._rules:
            raise UnknownNameError(
                "skill", skill, self.skills, source=self._source, line=None
            )
        return self._rules[skill]

    def primitive(self, name: str) -> DMP:
        """Return a primitive by name.

        Raises:
            UnknownNameError: no primitive of that name (lists the names).
        """
        if name not in self._primitives:
            raise UnknownNameError("primitive", name, self.names, source=self._source)
        return self._primitives[name]

    def skills_using(self, name: str) -> tuple[str, ...]:
        """The skills with a rule that chooses primitive ``name``."""
        self.primitive(name)
        return tuple(
            s for s, rs in self._rules.items() if any(r.primitive == name for r in rs)
        )

    def select(
        self, skill: str, context: PrimitiveContext | None = None
    ) -> PrimitiveChoice:
        """Choose the primitive for ``skill`` in ``context`` (first matching rule).

        Args:
            skill: the skill name, e.g. "grasp".
            context: what the skill knows (default: nothing known).

        Returns:
            The chosen primitive, its name and the rule index.

        Raises:
            UnknownNameError: ``skill`` is not in the library (lists the skills).
            NoMatchingPrimitiveError: no rule of the skill holds (lists the rules).
        """
        ctx = context if context is not None else PrimitiveContext()
        skill_rules = self.rules(skill)
        for index, rule in enumerate(skill_rules):
            if rule.matches(ctx):
                return PrimitiveChoice(
                    name=rule.primitive,
                    dmp=self._primitives[rule.primitive],
                    skill=skill,
                    rule=index,
                )
        raise NoMatchingPrimitiveError(
            skill,
            _describe_context(ctx),
            [r.describe() for r in skill_rules],
            source=self._source,
            line=self._skill_lines.get(skill),
        )

    def __repr__(self) -> str:
        return f"PrimitiveLibrary(primitives={self.names}, skills={self.skills})"


def _build_rule(
    spec: _RuleSpec, data: Any, loc: tuple[str | int, ...], path: Path
) -> SelectionRule:
    line = line_of(data, loc)
    conditions: dict[str, tuple[float | None, float | None]] = {}
    if spec.when is not None:
        for name in _RANGE_FIELDS:
            bounds = getattr(spec.when, name)
            if bounds is None:
                continue
            where = line_of(data, (*loc, "when", name))
            if bounds.min is None and bounds.max is None:
                raise LibraryError(
                    f"condition {name} gives neither min nor max",
                    source=path,
                    line=where,
                    fix="Give min, max or both, e.g. {max: 0.55}",
                )
            if (
                bounds.min is not None
                and bounds.max is not None
                and bounds.min >= bounds.max
            ):
                raise LibraryError(
                    f"condition {name}: min {bounds.min} is not below max {bounds.max}",
                    source=path,
                    line=where,
                    fix="Swap or correct the bounds",
                )
            conditions[name] = (bounds.min, bounds.max)
        if not conditions and spec.when.surface is None:
            raise LibraryError(
                "`when` tests nothing",
                source=path,
                line=line,
                choices=CONTEXT_FIELDS,
                fix="Test a context field or drop `when`",
            )
    return SelectionRule(
        primitive=spec.primitive,
        conditions=MappingProxyType(conditions),
        surface=None if spec.when is None else spec.when.surface,
        line=line,
    )


def _describe_context(context: PrimitiveContext) -> str:
    known = [
        f"{f}={getattr(context, f)}"
        for f in CONTEXT_FIELDS
        if getattr(context, f) is not None
    ]
    return "(" + (", ".join(known) if known else "nothing known") + ")"
