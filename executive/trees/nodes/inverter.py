"""``inverter: ~``: swap the child's SUCCESS and FAILURE (py_trees ``Inverter``)."""

from __future__ import annotations

import py_trees
from py_trees.behaviour import Behaviour

from executive.trees.nodes.decorator import DecoratorKind, DecoratorNodeKind, NoSettings

__all__ = ("InverterKind", "inverter")


def inverter(child: Behaviour, *, name: str = "inverter") -> Behaviour:
    """Swap SUCCESS and FAILURE of ``child``.

    Args:
        child: the node to invert.
        name: the node name.
    """
    return py_trees.decorators.Inverter(name=name, child=child)


class InverterKind(DecoratorNodeKind[NoSettings]):
    """``inverter: ~`` with ``name:`` and ``child:``."""

    name = DecoratorKind.INVERTER
    keys = ("inverter", "name", "child")
    settings_type = NoSettings

    def decorate(self, child: Behaviour, settings: NoSettings, name: str) -> Behaviour:
        """Wrap ``child`` in :func:`inverter`."""
        return inverter(child, name=name)
