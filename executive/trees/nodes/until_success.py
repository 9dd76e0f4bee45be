"""``until_success: ~``: re-run the child after every failure (``FailureIsRunning``).

Without limit: bound it with a ``timeout``.
"""

from __future__ import annotations

import py_trees
from py_trees.behaviour import Behaviour

from executive.trees.nodes.decorator import DecoratorKind, DecoratorNodeKind, NoSettings

__all__ = ("UntilSuccessKind", "until_success")


def until_success(child: Behaviour, *, name: str = "until_success") -> Behaviour:
    """Re-run ``child`` after every failure, without limit (bound it with a timeout).

    Args:
        child: the node to repeat until it succeeds.
        name: the node name.
    """
    return py_trees.decorators.FailureIsRunning(name=name, child=child)


class UntilSuccessKind(DecoratorNodeKind[NoSettings]):
    """``until_success: ~`` with ``name:`` and ``child:``."""

    name = DecoratorKind.UNTIL_SUCCESS
    keys = ("until_success", "name", "child")
    settings_type = NoSettings

    def decorate(self, child: Behaviour, settings: NoSettings, name: str) -> Behaviour:
        """Wrap ``child`` in :func:`until_success`."""
        return until_success(child, name=name)
