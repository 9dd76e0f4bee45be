"""``sequence: NAME``: children in order while they succeed (py_trees ``Sequence``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import py_trees

from executive.trees.nodes.composite import MemoryCompositeKind, MemoryCompositeSpec

__all__ = ("SequenceKind", "SequenceSpec")


@dataclass(frozen=True, slots=True, kw_only=True)
class SequenceSpec(MemoryCompositeSpec):
    """A ``sequence``: children in order until one does not succeed.

    Attributes:
        name: the node name.
        memory: resume at the RUNNING child (``True``) or re-tick from the first
            child every tick (``False``).
        children: at least one.
        where: file and line.
    """

    kind: ClassVar[str] = "sequence"


class SequenceKind(MemoryCompositeKind[SequenceSpec]):
    """``sequence: NAME`` with ``memory:`` (required) and ``children:``."""

    name = SequenceSpec.kind
    keys = ("sequence", "memory", "children")
    spec_type = SequenceSpec
    composite = py_trees.composites.Sequence
