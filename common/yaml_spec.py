"""YAML read once at the edge into frozen specs, with file and line in every error.

YAML is parsed with ruamel.yaml (round-trip mode, which keeps line numbers) and
validated with pydantic into frozen dataclasses. A spec dataclass opts into strict
keys with ``__pydantic_config__ = SPEC_CONFIG``; unknown keys are reported with the
allowed ones.
"""

from __future__ import annotations

import copy
import dataclasses
import difflib
import functools
import re
import types
import typing
from collections import OrderedDict
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, TypeVar

from pydantic import ConfigDict, TypeAdapter, ValidationError
from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.error import MarkedYAMLError, YAMLError
from ruamel.yaml.events import (
    AliasEvent,
    MappingEndEvent,
    MappingStartEvent,
    ScalarEvent,
    SequenceEndEvent,
    SequenceStartEvent,
)
from ruamel.yaml.parser import RoundTripParser

from common.errors import ConfigError

__all__ = (
    "MAX_YAML_BYTES",
    "MAX_YAML_DEPTH",
    "MAX_YAML_NODES",
    "SPEC_CONFIG",
    "line_of",
    "load_yaml",
    "parse_spec",
)

T = TypeVar("T")

#: Config for spec dataclasses: unknown keys are errors; numbers are not strings;
#: NaN and infinity are refused (``.nan`` or ``1e400`` in a file reach no solver).
SPEC_CONFIG = ConfigDict(
    extra="forbid", strict=False, coerce_numbers_to_str=False, allow_inf_nan=False
)


#: Limits on what a file may hold; each is stated in the message that enforces it.
#: The shipped files are below 100 KiB, nest at most 12 deep and use no aliases.
MAX_YAML_BYTES = 4 * 1024 * 1024
MAX_YAML_DEPTH = 64
#: Nodes a document may expand to once its aliases are followed (a "billion laughs"
#: document is tiny on disk and expands to 10^9).
MAX_YAML_NODES = 200_000

#: Tags that only restate a plain type (``!!str 5``); any other is refused.
_PLAIN_TAGS = frozenset(
    f"tag:yaml.org,2002:{name}"
    for name in ("str", "int", "float", "bool", "null", "map", "seq")
)

#: Characters YAML does not allow in a document (the C0 controls but tab, LF, CR).
_CONTROL = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f]")

#: Documents parsed in this process, by their text (most recently used last).
#: Every trial loads its task tree again, and a room task's tree with its
#: recovery subtrees is 36 files: 0.52 s of ruamel parsing each time, against
#: 3.4 ms for copying a parsed document (docs/speed.md). Keyed by the text, a
#: changed file is parsed again; each caller gets its own copy (line numbers
#: included, :func:`_copy_document`), so no caller sees another's changes.
_PARSED: OrderedDict[str, Any] = OrderedDict()
_PARSED_MAX = 256


def load_yaml(path: str | Path, *, what: str = "file") -> Any:
    """Read a YAML file, keeping line numbers; bad input never crashes or hangs.

    Every problem is a :class:`ConfigError` with the file and, where it has one,
    the line: a missing or unreadable file, bytes that are not UTF-8, control
    characters, a document over :data:`MAX_YAML_BYTES`, nesting deeper than
    :data:`MAX_YAML_DEPTH`, aliases that expand past :data:`MAX_YAML_NODES`, YAML
    syntax, duplicate keys, an empty document.

    Args:
        path: the file.
        what: what the file is, for messages ("task tree", "scene", ...).

    Returns:
        The document: ruamel ``CommentedMap``/``CommentedSeq`` (dict and list
        subclasses) that remember their lines.

    Raises:
        ConfigError: as above.
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError(
            f"{what} not found" if not path.exists() else f"{what} is not a file",
            source=path,
            fix="Check the path; it is resolved from the current directory",
        )
    text = _read_text(path, what)
    _check_text(text, path, what)
    parsed = _PARSED.get(text)
    if parsed is not None:
        _PARSED.move_to_end(text)
        return _copy_document(parsed)
    data = _parse(text, path, what)
    _PARSED[text] = data
    if len(_PARSED) > _PARSED_MAX:
        _PARSED.popitem(last=False)
    return _copy_document(data)


def _copy_document(node: Any) -> Any:
    """A copy of a parsed document: new maps and lists, with their line numbers.

    What :func:`copy.deepcopy` would give a reader (the values, the keys' and
    items' lines and columns), without copying ruamel's comment and formatting
    attributes node by node: ``deepcopy`` of the 18 kB appearance model took
    longer than parsing it (docs/speed.md). Scalars are immutable and shared; a
    container of another type (none that :func:`load_yaml` accepts) is deep-copied.
    """
    kind = type(node)
    copied: CommentedMap | CommentedSeq
    if kind is CommentedMap:
        copied = CommentedMap()
        for key, value in node.items():
            copied[key] = _copy_document(value)
    elif kind is CommentedSeq:
        copied = CommentedSeq([_copy_document(value) for value in node])
    elif isinstance(node, (dict, list, set)):
        return copy.deepcopy(node)
    else:
        return node
    lc = node.lc
    copied._yaml_set_line_col(lc.line, lc.col)
    if lc.data:
        copied.lc.data = {key: list(where) for key, where in lc.data.items()}
    return copied


def _parse(text: str, path: Path, what: str) -> Any:
    """The document in ``text`` (of ``path``), checked; see :func:`load_yaml`."""
    yaml = YAML(typ="rt")
    yaml.Parser = _CheckedParser
    yaml.parser.check = _EventCheck(path, what)
    try:
        data = yaml.load(text)
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = None if mark is None else mark.line + 1
        raise ConfigError(
            f"not valid YAML: {exc.problem or exc.context}",
            source=path,
            line=line,
            fix="Fix the YAML syntax at that line",
        ) from None
    except YAMLError as exc:
        raise ConfigError(f"not valid YAML: {exc}", source=path) from None
    except RecursionError:  # a safety net: _EventCheck bounds the depth
        raise ConfigError(
            f"{what} nests too deep to read",
            source=path,
            fix=f"Nest at most {MAX_YAML_DEPTH} levels",
        ) from None
    if data is None:
        raise ConfigError(
            f"{what} is empty", source=path, fix="Write the YAML document into it"
        )
    return data


def _read_text(path: Path, what: str) -> str:
    try:
        size = path.stat().st_size
        if size > MAX_YAML_BYTES:
            raise ConfigError(
                f"{what} is {size} bytes; at most {MAX_YAML_BYTES} are read",
                source=path,
                fix="Is this the right file?",
            )
        raw = path.read_bytes()
    except OSError as exc:
        raise ConfigError(
            f"cannot read {what}: {exc.strerror or exc}", source=path
        ) from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise ConfigError(
            f"{what} is not UTF-8 text (byte {raw[exc.start]:#04x})",
            source=path,
            line=line,
            fix="Save the file as UTF-8",
        ) from None


def _check_text(text: str, path: Path, what: str) -> None:
    """Control characters, and flow nesting (which ruamel scans in quadratic time)."""
    bad = _CONTROL.search(text)
    if bad is not None:
        raise ConfigError(
            f"{what} holds the control character {ord(bad.group()):#04x}, "
            "which YAML does not allow",
            source=path,
            line=text.count("\n", 0, bad.start()) + 1,
            fix="Remove it (a file saved from a binary or a copy from a terminal?)",
        )
    depth = 0
    quote = ""
    for index, char in enumerate(text):
        if quote:
            if char in (quote, "\n"):
                quote = ""
        elif char in "\"'":
            quote = char
        elif char == "#":
            quote = "\n"  # a comment runs to the end of the line
        elif char in "[{":
            depth += 1
            if depth > MAX_YAML_DEPTH:
                raise ConfigError(
                    f"{what} nests brackets more than {MAX_YAML_DEPTH} deep",
                    source=path,
                    line=text.count("\n", 0, index) + 1,
                    fix=f"Nest at most {MAX_YAML_DEPTH} levels",
                )
        elif char in "]}":
            depth = max(0, depth - 1)


class _EventCheck:
    """Nesting depth, tags and the size the document expands to with its aliases.

    Fed the parser's events one at a time, as the composer takes them
    (:class:`_CheckedParser`), so a document is scanned once to check and load it.
    It raises before the composer goes a level deeper than :data:`MAX_YAML_DEPTH`,
    and before anything is built from a document past :data:`MAX_YAML_NODES`
    (the composer shares an alias's node, the constructor builds it once).
    """

    def __init__(self, path: Path, what: str) -> None:
        self._path, self._what = path, what
        # The expanded size of each collection still open, and of each anchored node.
        self._open_sizes: list[int] = []
        self._anchor_of: list[str | None] = []
        self._anchored: dict[str, int] = {}
        self._total = 0

    def see(self, event: Any) -> None:
        """Check one event (in document order)."""
        path, what = self._path, self._what
        open_sizes = self._open_sizes
        tag = getattr(event, "tag", None)
        if tag is not None and str(tag) not in _PLAIN_TAGS:
            raise ConfigError(
                f"{what} uses the YAML tag {tag}; Lucy's files are plain YAML",
                source=path,
                line=event.start_mark.line + 1,
                fix="Remove the tag",
            )
        if isinstance(event, (MappingStartEvent, SequenceStartEvent)):
            if len(open_sizes) >= MAX_YAML_DEPTH:
                raise ConfigError(
                    f"{what} nests more than {MAX_YAML_DEPTH} levels deep",
                    source=path,
                    line=event.start_mark.line + 1,
                    fix=f"Nest at most {MAX_YAML_DEPTH} levels",
                )
            open_sizes.append(1)
            self._anchor_of.append(event.anchor)
            return
        if isinstance(event, (MappingEndEvent, SequenceEndEvent)):
            size = open_sizes.pop()
            anchor = self._anchor_of.pop()
            if anchor is not None:
                self._anchored[anchor] = size
        elif isinstance(event, AliasEvent):
            size = self._anchored.get(event.anchor, 1)
        elif isinstance(event, ScalarEvent):
            size = 1
            if event.anchor is not None:
                self._anchored[event.anchor] = 1
        else:
            return
        if open_sizes:
            open_sizes[-1] += size
        self._total = max(self._total, sum(open_sizes), size)
        if self._total > MAX_YAML_NODES:
            raise ConfigError(
                f"{what} expands to more than {MAX_YAML_NODES} values through its "
                "aliases (*name)",
                source=path,
                line=event.start_mark.line + 1,
                fix="Write the values out, or use fewer aliases",
            )


class _CheckedParser(RoundTripParser):
    """ruamel's round-trip parser, each event checked as the composer takes it.

    ``YAML.Parser`` is the class ruamel builds its parser from; the composer takes
    every event through :meth:`get_event`. Before, the document was parsed twice,
    once to check it and once to load it: the appearance model and the primitive
    library, read by every process that builds a rig, took about 1 s that way
    (docs/speed.md, the fifth round).
    """

    check: _EventCheck | None = None

    def get_event(self) -> Any:
        event = super().get_event()
        if self.check is not None:
            self.check.see(event)
        return event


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
    if dataclasses.is_dataclass(cls) and not isinstance(data, Mapping):
        raise ConfigError(
            f"a {what} must be a mapping of keys to values, got "
            f"{type(data).__name__ if data is not None else 'nothing'}",
            source=source,
            line=line_of(data, ()),
            choices=_field_names(cls),
        )
    try:
        return typing.cast(T, _cached_adapter(cls).validate_python(data))
    except ValidationError as exc:
        raise _to_config_error(exc, cls, data, source, what) from None


def _to_config_error(
    exc: ValidationError, cls: Any, data: Any, source: str | Path | None, what: str
) -> ConfigError:
    errors = exc.errors()
    # An unknown key explains a missing one when it is its misspelling
    # ("placment" for "placement"): report the unknown key, at its own line.
    unknown = [e for e in errors if e["type"] in _UNKNOWN]
    err = unknown[0] if unknown else errors[0]
    loc = tuple(k for k in err["loc"] if isinstance(k, (int, str)))
    where = ".".join(str(k) for k in loc) or "(top level)"
    line = line_of(data, loc)
    kind = err["type"]
    if kind in _UNKNOWN:
        parent = _type_at(cls, loc[:-1])
        allowed = _field_names(parent)
        close = difflib.get_close_matches(str(loc[-1]), allowed, n=1, cutoff=0.6)
        return ConfigError(
            f"unknown key {loc[-1]!r} in {what}"
            + (f" at {'.'.join(map(str, loc[:-1]))}" if loc[:-1] else ""),
            source=source,
            line=line,
            choices=allowed,
            fix=f"Did you mean {close[0]!r}?"
            if close
            else "Remove it or correct its spelling",
        )
    if kind in {"missing", "missing_keyword_argument"}:
        if loc and isinstance(loc[-1], int):
            # A tuple of fixed length got too few values ("rgba: [1, 0, 0]").
            given = _value_at(data, loc[:-1])
            count = len(given) if isinstance(given, Sequence) else loc[-1]
            args = typing.get_args(_raw_type_at(cls, loc[:-1]))
            wanted = str(len(args)) if args and Ellipsis not in args else f"> {loc[-1]}"
            return ConfigError(
                f"{'.'.join(map(str, loc[:-1]))}: expected {wanted} values, "
                f"got {count}",
                source=source,
                line=line_of(data, loc[:-1]),
                fix=f"Give {'.'.join(map(str, loc[:-1]))} all its values",
            )
        parent = _type_at(cls, loc[:-1])
        return ConfigError(
            f"missing required key {loc[-1]!r} in {what}"
            + (f" at {'.'.join(map(str, loc[:-1]))}" if loc[:-1] else ""),
            source=source,
            line=line_of(data, loc[:-1]),
            choices=_field_names(parent),
            fix=f"Add {loc[-1]!r}",
        )
    if kind == "too_long" and loc:
        return ConfigError(
            f"{where}: {err['msg']}",
            source=source,
            line=line,
            fix=f"Give {where} exactly the values it takes",
        )
    if kind == "value_error":
        # A check across fields (a __post_init__) fails for the section: point at
        # the first field its message names, and do not echo the whole section.
        message = str(err["msg"]).removeprefix("Value error, ")
        section = _type_at(cls, loc)
        found = [
            (m.start(), f)
            for f in _field_names(section)
            if (m := re.search(rf"\b{f}\b", message)) is not None
        ]
        if found:
            line = line_of(data, (*loc, min(found)[1])) or line
        return ConfigError(f"{where}: {message}", source=source, line=line)
    return ConfigError(
        f"{where}: {err['msg']} (got {_short(err.get('input'))})",
        source=source,
        line=line,
    )


_UNKNOWN = frozenset({"unexpected_keyword_argument", "extra_forbidden"})


def _value_at(data: Any, loc: Sequence[int | str]) -> Any:
    node = data
    for key in loc:
        try:
            node = node[key]
        except (KeyError, IndexError, TypeError):
            return None
    return node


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


def _raw_type_at(tp: Any, loc: Sequence[int | str]) -> Any:
    """The annotation at ``loc`` itself (a ``tuple[...]``), not a dataclass in it."""
    if not loc:
        return tp
    parent = _type_at(tp, loc[:-1])
    if dataclasses.is_dataclass(parent) and isinstance(parent, type):
        found = typing.get_type_hints(parent).get(str(loc[-1]))
        return (
            typing.get_args(found)[0]
            if typing.get_origin(found) is typing.Annotated
            else found
        )
    return None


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
