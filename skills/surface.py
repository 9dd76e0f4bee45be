"""Which kind of surface a target stands on: a high one or a low one.

The paper used one pregrasp configuration per surface and a lower one for objects
below 0.5 m. Skills choose per surface class from the *detected* table height.
"""

from __future__ import annotations

from typing import Literal

__all__ = ("SurfaceChoice", "SurfaceClass", "surface_class")

#: A surface class, as the skills' params name it.
SurfaceClass = Literal["high", "low"]
#: What a skill's ``surface`` param may say: a class, or ``auto`` (from height).
SurfaceChoice = Literal["auto", "high", "low"]


def surface_class(
    choice: SurfaceChoice, table_height_m: float, low_below_m: float
) -> SurfaceClass:
    """The surface class for a target.

    Args:
        choice: ``auto`` decides from the height; ``high``/``low`` force a class.
        table_height_m: the detected height of the surface [m].
        low_below_m: surfaces lower than this are ``low`` [m].

    Returns:
        ``"low"`` or ``"high"``.
    """
    if choice != "auto":
        return choice
    return "low" if table_height_m < low_below_m else "high"
