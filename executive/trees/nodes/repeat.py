"""``repeat: {times: N}``: run the child until it has succeeded N times (``Repeat``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated

import py_trees
from py_trees.behaviour import Behaviour
from pydantic import Field

from executive.trees.nodes.decorator import (
    DecoratorKind,
    DecoratorNodeKind,
    DecoratorSettings,
)

__all__ = ("RepeatKind", "RepeatSettings", "repeat")


@dataclass(frozen=True, slots=True, kw_only=True)
class RepeatSettings(DecoratorSettings):
    """``repeat: {times: N}``.

    Attributes:
        times: successes of the child needed (>= 1).
    """

    times: Annotated[int, Field(ge=1)]


def repeat(child: Behaviour, *, times: int, name: str = "repeat") -> Behaviour:
    """Run ``child`` until it has succeeded ``times`` times; a failure fails.

    Args:
        child: the node to repeat.
        times: successes needed (>= 1).
        name: the node name.

    Raises:
        ValueError: ``times`` < 1.
    """
    if times < 1:
        raise ValueError(f"repeat times must be >= 1, got {times}")
    return py_trees.decorators.Repeat(name=name, child=child, num_success=times)


class RepeatKind(DecoratorNodeKind[RepeatSettings]):
    """``repeat: {times: N}`` with ``name:`` and ``child:``."""

    name = DecoratorKind.REPEAT
    keys = ("repeat", "name", "child")
    settings_type = RepeatSettings

    def decorate(
        self, child: Behaviour, settings: RepeatSettings, name: str
    ) -> Behaviour:
        """Wrap ``child`` in :func:`repeat`."""
        return repeat(child, times=settings.times, name=name)
