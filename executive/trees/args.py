"""Tree arguments: ``{name}`` substitution in the string values of a tree file.

A tree file declares its arguments under ``args:`` (name -> default, ``null`` for a
required one). Every string value in the file may refer to them:

- a string that is exactly ``"{name}"`` becomes the argument's value with its YAML
  type (``standoff_m: "{standoff}"`` gives a float);
- elsewhere ``{name}`` is replaced by the value's text (``"{object}_pose"``);
- ``{{`` and ``}}`` stand for literal braces.
"""

from __future__ import annotations

import copy
import re
from collections.abc import Mapping, MutableMapping
from pathlib import Path
from typing import Any

from executive.errors import TreeArgumentError

__all__ = (
    "ARG_NAME_PATTERN",
    "ArgValue",
    "plain_scalar",
    "substitute",
    "substitute_deep",
)

#: A tree argument's value: a YAML scalar.
ArgValue = str | int | float | bool

#: What an argument name looks like.
ARG_NAME_PATTERN = r"[A-Za-z_][A-Za-z0-9_]*"

_TOKEN = re.compile(r"\{\{|\}\}|\{(" + ARG_NAME_PATTERN + r")\}")
_WHOLE = re.compile(r"\{(" + ARG_NAME_PATTERN + r")\}")


def plain_scalar(value: Any) -> Any:
    """Return ``value`` as a plain Python scalar (ruamel subclasses removed).

    Args:
        value: a YAML value.

    Returns:
        ``bool``, ``int``, ``float`` or ``str`` for those types; anything else
        unchanged.
    """
    if isinstance(value, bool):
        return bool(value)
    if isinstance(value, int):
        return int(value)
    if isinstance(value, float):
        return float(value)
    if isinstance(value, str):
        return str(value)
    return value


def substitute(
    text: str,
    args: Mapping[str, ArgValue],
    *,
    source: Path,
    line: int | None,
) -> ArgValue:
    """Replace ``{name}`` references in one string.

    Args:
        text: the string from the tree file.
        args: the arguments in scope.
        source: the file, for errors.
        line: the string's line, for errors.

    Returns:
        The argument itself when ``text`` is exactly ``"{name}"``, else the string
        with every reference replaced by its value's text.

    Raises:
        TreeArgumentError: a reference to an argument the tree does not declare.
    """
    whole = _WHOLE.fullmatch(text)
    if whole is not None:
        return _lookup(whole.group(1), args, source, line)

    def replace(match: re.Match[str]) -> str:
        token = match.group(0)
        if token == "{{":
            return "{"
        if token == "}}":
            return "}"
        return _text(_lookup(match.group(1), args, source, line))

    return _TOKEN.sub(replace, text)


def substitute_deep(
    data: Any, args: Mapping[str, ArgValue], *, source: Path, line: int | None
) -> Any:
    """Substitute every string value inside a YAML mapping or list.

    Mapping keys are left alone. The input is not changed: a deep copy (which
    keeps ruamel's line numbers, so later errors still point at the right line) is
    substituted and returned.

    Args:
        data: a ruamel node or a plain value.
        args: the arguments in scope.
        source: the file, for errors.
        line: fallback line, for errors.

    Returns:
        The substituted copy.

    Raises:
        TreeArgumentError: a reference to an undeclared argument.
    """
    result = copy.deepcopy(data)
    return _walk(result, args, source, line)


def _walk(
    data: Any, args: Mapping[str, ArgValue], source: Path, line: int | None
) -> Any:
    if isinstance(data, str):
        return substitute(data, args, source=source, line=line)
    if isinstance(data, MutableMapping):
        for key in list(data.keys()):
            data[key] = _walk(data[key], args, source, _line(data, key, line))
        return data
    if isinstance(data, list):
        for index, item in enumerate(data):
            data[index] = _walk(item, args, source, _line(data, index, line))
        return data
    return plain_scalar(data)


def _line(node: Any, key: Any, fallback: int | None) -> int | None:
    lc = getattr(node, "lc", None)
    if lc is None:
        return fallback
    try:
        found = lc.key(key) if isinstance(node, Mapping) else lc.item(key)
    except (KeyError, IndexError, TypeError):
        return fallback
    return int(found[0]) + 1


def _lookup(
    name: str, args: Mapping[str, ArgValue], source: Path, line: int | None
) -> ArgValue:
    if name not in args:
        raise TreeArgumentError(
            f"'{{{name}}}' refers to an argument this tree does not declare",
            name=name,
            source=source,
            line=line,
            choices=sorted(args),
            fix="Declare it under args: at the top of the file, or write {{ for a "
            "literal brace",
        )
    return args[name]


def _text(value: ArgValue) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)
