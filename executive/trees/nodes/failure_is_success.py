"""``failure_is_success: ~``: an optional step; a failure counts as SUCCESS."""

from __future__ import annotations

import py_trees
from py_trees.behaviour import Behaviour

from executive.trees.nodes.decorator import DecoratorKind, DecoratorNodeKind, NoSettings

__all__ = ("FailureIsSuccessKind", "failure_is_success")


def failure_is_success(
    child: Behaviour, *, name: str = "failure_is_success"
) -> Behaviour:
    """Report a failure of ``child`` as SUCCESS (an optional step).

    Args:
        child: the optional node.
        name: the node name.
    """
    return py_trees.decorators.FailureIsSuccess(name=name, child=child)


class FailureIsSuccessKind(DecoratorNodeKind[NoSettings]):
    """``failure_is_success: ~`` with ``name:`` and ``child:``."""

    name = DecoratorKind.FAILURE_IS_SUCCESS
    keys = ("failure_is_success", "name", "child")
    settings_type = NoSettings

    def decorate(self, child: Behaviour, settings: NoSettings, name: str) -> Behaviour:
        """Wrap ``child`` in :func:`failure_is_success`."""
        return failure_is_success(child, name=name)
