"""YAML read once at the edge into frozen specs, with file and line in every error.

YAML is parsed with ruamel.yaml (round-trip mode, which keeps line numbers) and
validated with pydantic into frozen dataclasses. A spec dataclass opts into strict
keys with ``__pydantic_config__ = SPEC_CONFIG``; unknown keys are reported with the
allowed ones.
"""

from __future__ import annotations

import dataclasses
import functools
import types
import typing
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, TypeVar

from pydantic import ConfigDict, TypeAdapter, ValidationError
from ruamel.yaml import YAML
from ruamel.yaml.error import MarkedYAMLError

from common.errors import ConfigError

__all__ = ("SPEC_CONFIG", "line_of", "load_yaml", "parse_spec")

T = TypeVar("T")

#: Config for spec dataclasses: unknown keys are errors; numbers are not strings.
SPEC_CONFIG = ConfigDict(extra="forbid", strict=False, coerce_numbers_to_str=False)


def load_yaml(path: str | Path, *, what: str = "file") -> Any:
    """Read a YAML file, keeping line numbers.

    Args:
        path: the file.
        what: what the file is, for messages ("task tree", "scene", ...).

    Returns:
        The document: ruamel ``CommentedMap``/``CommentedSeq`` (dict and list
        subclasses) that remember their lines.

    Raises:
        ConfigError: the file is missing, unreadable, not YAML or empty.
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError(
            f"{what} not found",
            source=path,
            fix="Check the path; it is resolved from the current directory",
        )
    yaml = YAML(typ="rt")
    try:
        with path.open(encoding="utf-8") as stream:
            data = yaml.load(stream)
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = None if mark is None else mark.line + 1
        raise ConfigError(
            f"not valid YAML: {exc.problem or exc.context}",
            source=path,
            line=line,
            fix="Fix the YAML syntax at that line",
        ) from exc
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"cannot read {what}: {exc}", source=path) from exc
    if data is None:
        raise ConfigError(
            f"{what} is empty", source=path, fix="Write the YAML document into it"
        )
    return data


def line_of(node: Any, loc: Sequence[int | str]) -> int | None:
    """Return the 1-based line of ``loc`` inside a ruamel node, or ``None``.

    Args:
        node: a document from :func:`load_yaml` (or a plain value: no line).
        loc: keys and indices from the node to the value.
    """
    line: int | None = _own_line(node)
    for key in loc:
        lc = getattr(node, "lc", None)
        try:
            if isinstance(node, Mapping) and key in node:
                if lc is not None:
                    line = lc.key(key)[0] + 1
                node = node[key]
            elif isinstance(node, list) and isinstance(key, int) and key < len(node):
                if lc is not None:
                    line = lc.item(key)[0] + 1
                node = node[key]
            else:
                break
        except (KeyError, IndexError, TypeError):
            break
    return line


def _own_line(node: Any) -> int | None:
    lc = getattr(node, "lc", None)
    return None if lc is None or lc.line is None else int(lc.line) + 1


@functools.cache
def _adapter(cls: Any) -> TypeAdapter[Any]:
    return TypeAdapter(cls)


def _cached_adapter(cls: type[Any]) -> TypeAdapter[Any]:
    # Building a TypeAdapter compiles a validator; keep one per spec type.
    return _adapter(typing.cast(Any, cls))


def parse_spec(
    cls: type[T],
    data: Any,
    *,
    source: str | Path | None,
    what: str = "spec",
) -> T:
    """Validate YAML data into a frozen spec.

    Args:
        cls: the spec type (a dataclass with ``SPEC_CONFIG``, or any type pydantic
            validates).
        data: the parsed YAML (ruamel nodes keep line numbers for the message).
        source: the file it came from, for the message.
        what: what is being parsed, for the message.

    Returns:
        The validated spec.

    Raises:
        ConfigError: the first problem, with file, line, the offending key and the
            allowed keys or values.
    """
    try:
        return typing.cast(T, _cached_adapter(cls).validate_python(data))
    except ValidationError as exc:
        raise _to_config_error(exc, cls, data, source, what) from None


def _to_config_error(
    exc: ValidationError, cls: Any, data: Any, source: str | Path | None, what: str
) -> ConfigError:
    err = exc.errors()[0]
    loc = tuple(k for k in err["loc"] if isinstance(k, (int, str)))
    where = ".".join(str(k) for k in loc) or "(top level)"
    line = line_of(data, loc)
    kind = err["type"]
    if kind in ("unexpected_keyword_argument", "extra_forbidden"):
        parent = _type_at(cls, loc[:-1])
        allowed = _field_names(parent)
        return ConfigError(
            f"unknown key {loc[-1]!r} in {what}"
            + (f" at {'.'.join(map(str, loc[:-1]))}" if loc[:-1] else ""),
            source=source,
            line=line,
            choices=allowed,
            fix="Remove it or correct its spelling",
        )
    if kind in {"missing", "missing_keyword_argument"}:
        return ConfigError(
            f"missing required key {loc[-1]!r} in {what}",
            source=source,
            line=line_of(data, loc[:-1]),
            fix=f"Add {loc[-1]!r}",
        )
    return ConfigError(
        f"{where}: {err['msg']} (got {_short(err.get('input'))})",
        source=source,
        line=line,
    )


def _short(value: Any) -> str:
    text = repr(_plain(value))
    return text if len(text) <= 60 else text[:57] + "..."


def _plain(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    return value


def _field_names(tp: Any) -> tuple[str, ...]:
    if dataclasses.is_dataclass(tp):
        return tuple(f.name for f in dataclasses.fields(tp))
    return ()


def _type_at(tp: Any, loc: Sequence[int | str]) -> Any:
    """Walk type annotations along ``loc`` to find the type of the value there."""
    for key in loc:
        tp = _unwrap(tp)
        if dataclasses.is_dataclass(tp) and isinstance(tp, type):
            hints = typing.get_type_hints(tp)
            if key not in hints:
                return None
            tp = hints[str(key)]
            continue
        args = typing.get_args(tp)
        origin = typing.get_origin(tp)
        if origin in (tuple, list, Sequence) and args:
            tp = args[0]
        elif origin in (dict, Mapping) and len(args) == 2:
            tp = args[1]
        else:
            return None
    return _unwrap(tp)


def _unwrap(tp: Any) -> Any:
    """Pick the dataclass out of ``Optional[X]`` / ``X | Y`` when there is one."""
    origin = typing.get_origin(tp)
    if origin is typing.Union or origin is types.UnionType:
        for arg in typing.get_args(tp):
            if dataclasses.is_dataclass(arg):
                return arg
    if origin is typing.Annotated:
        return _unwrap(typing.get_args(tp)[0])
    return tp
