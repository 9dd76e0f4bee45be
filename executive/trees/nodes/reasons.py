"""Failure reasons written in a tree file (``failed_with:``), checked with their line.

``failed_with`` conditions and the branches of ``recover`` name failure reasons;
both parse the list here so an unknown or repeated reason is one clear error (file,
line, the valid reasons) before anything runs.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from common.errors import did_you_mean
from common.yaml_spec import line_of
from executive.errors import TreeValueError
from executive.trees.nodes.context import ParseContext
from skills.failure import FailureReason

__all__ = ("REASON_NAMES", "parse_reasons")

#: Every reason a tree may name, in the order of :class:`FailureReason`.
REASON_NAMES: tuple[str, ...] = tuple(r.value for r in FailureReason)


def parse_reasons(
    raw: Mapping[str, Any], key: str, ctx: ParseContext
) -> tuple[FailureReason, ...]:
    """Parse ``raw[key]``: one reason or a non-empty list of distinct reasons.

    Args:
        raw: the mapping holding the list.
        key: its key (``failed_with``).
        ctx: the node's parsing context.

    Returns:
        The reasons, in the order written.

    Raises:
        TreeValueError: not a reason or a list of them, an empty list, an unknown
            reason (listing the valid ones), or one named twice.
    """
    line = line_of(raw, (key,)) or ctx.where.line
    value = raw.get(key)
    items: Sequence[Any]
    if isinstance(value, str):
        items = [value]
    elif isinstance(value, Sequence) and value:
        items = value
    else:
        raise TreeValueError(
            f"{key}: takes a failure reason or a non-empty list of them, got {value!r}",
            name=key,
            source=ctx.source,
            line=line,
            choices=REASON_NAMES,
            fix=f"Write e.g. {key}: [missed_grasp, slip]",
        )
    reasons: list[FailureReason] = []
    for index in range(len(items)):
        name = ctx.scalar(items, index)
        item_line = line_of(items, (index,)) or line
        if not isinstance(name, str) or name not in REASON_NAMES:
            raise TreeValueError(
                f"unknown failure reason {name!r} in {key}",
                name=str(name),
                source=ctx.source,
                line=item_line,
                choices=REASON_NAMES,
                fix=did_you_mean(str(name), REASON_NAMES)
                or "Use a reason of docs/failures.md",
            )
        reason = FailureReason(name)
        if reason in reasons:
            raise TreeValueError(
                f"failure reason {name!r} is named twice in {key}",
                name=name,
                source=ctx.source,
                line=item_line,
                fix="Name each reason once",
            )
        reasons.append(reason)
    return tuple(reasons)
