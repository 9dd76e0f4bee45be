"""``retry: {attempts: N}``: re-run the child after a failure (py_trees ``Retry``)."""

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

__all__ = ("RetryKind", "RetrySettings", "retry")


@dataclass(frozen=True, slots=True, kw_only=True)
class RetrySettings(DecoratorSettings):
    """``retry: {attempts: N}``.

    Attributes:
        attempts: runs of the child in all, the first included (>= 1).
    """

    attempts: Annotated[int, Field(ge=1)]


def retry(child: Behaviour, *, attempts: int, name: str = "retry") -> Behaviour:
    """Re-run ``child`` after a failure, ``attempts`` runs in all.

    Each failed attempt but the last reports RUNNING; the child re-initialises on
    the next tick. The last failure fails the decorator.

    Args:
        child: the node to retry.
        attempts: runs in all, the first included (>= 1).
        name: the node name.

    Raises:
        ValueError: ``attempts`` < 1.
    """
    if attempts < 1:
        raise ValueError(f"retry attempts must be >= 1, got {attempts}")
    return py_trees.decorators.Retry(name=name, child=child, num_failures=attempts)


class RetryKind(DecoratorNodeKind[RetrySettings]):
    """``retry: {attempts: N}`` with ``name:`` and ``child:``."""

    name = DecoratorKind.RETRY
    keys = ("retry", "name", "child")
    settings_type = RetrySettings

    def decorate(
        self, child: Behaviour, settings: RetrySettings, name: str
    ) -> Behaviour:
        """Wrap ``child`` in :func:`retry`."""
        return retry(child, attempts=settings.attempts, name=name)
