"""``selector: NAME``: children in priority order until one does not fail.

The stock py_trees ``Selector`` (a fallback).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import py_trees

from executive.trees.nodes.composite import MemoryCompositeKind, MemoryCompositeSpec

__all__ = ("SelectorKind", "SelectorSpec")


@dataclass(frozen=True, slots=True, kw_only=True)
class SelectorSpec(MemoryCompositeSpec):
    """A ``selector``: children in priority order until one does not fail.

    Attributes:
        name: the node name.
        memory: resume at the RUNNING child (``True``) or re-check higher
            priorities every tick (``False``).
        children: at least one.
        where: file and line.
    """

    kind: ClassVar[str] = "selector"


class SelectorKind(MemoryCompositeKind[SelectorSpec]):
    """``selector: NAME`` with ``memory:`` (required) and ``children:``."""

    name = SelectorSpec.kind
    keys = ("selector", "memory", "children")
    spec_type = SelectorSpec
    composite = py_trees.composites.Selector
