"""``timeout: {duration_s: T}``: fail a child still running after T sim seconds.

The decorator is :class:`executive.trees.decorators.SimTimeout`, not py_trees'
``Timeout``, which reads the wall clock (STYLE principle 9).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated

from py_trees.behaviour import Behaviour
from pydantic import Field

from executive.trees.decorators import SimTimeout
from executive.trees.nodes.decorator import (
    DecoratorKind,
    DecoratorNodeKind,
    DecoratorSettings,
)

__all__ = ("TimeoutKind", "TimeoutSettings", "timeout")


@dataclass(frozen=True, slots=True, kw_only=True)
class TimeoutSettings(DecoratorSettings):
    """``timeout: {duration_s: T}``.

    Attributes:
        duration_s: sim time the child may stay RUNNING after entry [s] (> 0).
    """

    duration_s: Annotated[float, Field(gt=0.0)]


def timeout(child: Behaviour, *, duration_s: float, name: str = "timeout") -> Behaviour:
    """Fail ``child`` if it still runs ``duration_s`` of sim time after entry.

    Args:
        child: the node to limit.
        duration_s: the limit [s] of sim time.
        name: the node name.
    """
    return SimTimeout(name=name, child=child, duration_s=duration_s)


class TimeoutKind(DecoratorNodeKind[TimeoutSettings]):
    """``timeout: {duration_s: T}`` with ``name:`` and ``child:``."""

    name = DecoratorKind.TIMEOUT
    keys = ("timeout", "name", "child")
    settings_type = TimeoutSettings

    def decorate(
        self, child: Behaviour, settings: TimeoutSettings, name: str
    ) -> Behaviour:
        """Wrap ``child`` in :func:`timeout`."""
        return timeout(child, duration_s=settings.duration_s, name=name)
