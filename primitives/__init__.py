"""Motion maths: dynamic movement primitives learned from demonstration.

numpy and scipy only; no simulator, no behaviour trees.
"""

from primitives.errors import PrimitiveError

__all__ = ("PrimitiveError",)
