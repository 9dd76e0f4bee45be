"""Which kind of surface a target stands on: a high one or a low one.

The paper used one pregrasp configuration per surface and a lower one for objects
below 0.5 m. Skills choose per surface class from the *detected* table height and
the robot file's ``low_surface_below_m``, the one place the threshold is written
(align, pregrasp and the primitive library's ``surface:`` rules all use it).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

if TYPE_CHECKING:
    from skills.target import Target
    from world.robot.spec import RobotSpec

__all__ = ("SurfaceChoice", "SurfaceClass", "surface_class", "target_surface")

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


def target_surface(
    choice: SurfaceChoice, target: Target, robot: RobotSpec
) -> SurfaceClass:
    """The surface class of a target, by the robot file's threshold.

    Args:
        choice: ``auto`` decides from the detected height; ``high``/``low`` force it.
        target: what the skill acts on (its ``table_height_m``).
        robot: the robot file (its ``low_surface_below_m``).

    Returns:
        ``"low"`` or ``"high"``.
    """
    return surface_class(choice, target.table_height_m, robot.low_surface_below_m)
