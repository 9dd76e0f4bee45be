"""Reading a versioned YAML file of ``primitives`` into its spec (shared steps)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, TypeVar

from common import ConfigError, line_of, load_yaml, parse_spec
from primitives.errors import UnsupportedSchemaError

T = TypeVar("T")


def load_versioned(
    path: Path,
    spec_type: type[T],
    *,
    what: str,
    schema_version: int,
    error: type[ConfigError],
    not_a_mapping: str,
    fix: str | None = None,
) -> tuple[T, Mapping[str, Any]]:
    """Load a YAML file, check its ``schema_version`` and validate it into a spec.

    Args:
        path: the file.
        spec_type: the spec dataclass.
        what: what the file is, for messages.
        schema_version: the one version this Lucy reads.
        error: the error type for every problem but the version (it keeps the
            file, line, choices and fix of the underlying error).
        not_a_mapping: the message when the document is not a mapping.
        fix: the fix when the document is not a mapping.

    Returns:
        The spec and the raw document (with line numbers, for further checks).

    Raises:
        ConfigError: of type ``error``: missing file, bad YAML, not a mapping,
            unknown or missing keys, wrong types.
        UnsupportedSchemaError: another or no ``schema_version``.
    """
    try:
        data = load_yaml(path, what=what)
    except ConfigError as exc:
        raise error(exc.problem, source=exc.source, line=exc.line, fix=exc.fix) from exc
    if not isinstance(data, Mapping):
        raise error(not_a_mapping, source=path, line=1, fix=fix)
    version = data.get("schema_version")
    if version != schema_version or isinstance(version, bool):
        raise UnsupportedSchemaError(
            version,
            (schema_version,),
            source=path,
            line=line_of(data, ("schema_version",)) or 1,
        )
    try:
        spec = parse_spec(spec_type, data, source=path, what=what)
    except ConfigError as exc:
        raise error(
            exc.problem,
            source=exc.source,
            line=exc.line,
            choices=exc.choices,
            fix=exc.fix,
        ) from exc
    return spec, data
