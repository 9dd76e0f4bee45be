"""What ``sequence`` and ``selector`` share: the explicit ``memory:`` flag.

Both route their children in order, and both behave quite differently with and
without memory, so a tree must always say which it means (STYLE principle 7:
``memory=`` is always explicit).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from executive.errors import TreeKeyError
from executive.trees.nodes.context import ParseContext

__all__ = ("parse_memory",)


def parse_memory(
    raw: Mapping[str, Any], ctx: ParseContext, *, kind: str, name: str
) -> bool:
    """Return the composite's ``memory:``, which must be written.

    Args:
        raw: the composite's mapping.
        ctx: its parsing context.
        kind: ``sequence`` or ``selector``, for the message.
        name: the composite's name, for the message.

    Raises:
        TreeKeyError: no ``memory:``.
        TreeValueError: not ``true`` or ``false``.
    """
    if "memory" not in raw:
        raise TreeKeyError(
            f"{kind} {name!r} needs an explicit memory: true or false",
            name="memory",
            source=ctx.source,
            line=ctx.where.line,
            choices=("true", "false"),
            fix="memory: true resumes at the RUNNING child; memory: false "
            "re-ticks from the first child every tick",
        )
    return ctx.flag(raw, "memory")
