"""Small-vector helpers for the control loop (private to the whole-body package)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ("norm",)


def norm(vector: NDArray[np.float64]) -> float:
    """Euclidean norm of a 2- or 3-vector.

    Args:
        vector: the vector, shape ``(n,)``.

    Returns:
        Its length, the same value as ``np.linalg.norm`` (the square root of the
        dot product).
    """
    # np.linalg.norm costs several microseconds of overhead per call on these
    # 2- and 3-vectors; the control loop calls it a handful of times per period.
    return math.sqrt(float(vector @ vector))
