"""Which primitive a skill runs, from the library by context (many-to-many).

``grasp`` and ``place`` both ask the library for the primitive of their skill in
the context of their target (surface height, object size), unless the tree names
one; the server then follows its position part.
"""

from __future__ import annotations

import numpy as np

from primitives import DMPStepper, PrimitiveContext, PrimitiveLibrary
from primitives.errors import NoMatchingPrimitiveError
from skills.failure import FailureReason
from skills.steps import CheckStep, Step
from skills.surface import SurfaceClass
from skills.target import Target
from world.wholebody.motion import MotionSource

__all__ = ("choose_motion", "no_primitive_plan")

#: The dimensions the whole-body server follows.
_POSITION = ("x", "y", "z")


def choose_motion(
    library: PrimitiveLibrary,
    skill: str,
    primitive: str,
    target: Target,
    surface: SurfaceClass,
) -> MotionSource | str:
    """The position stepper of the primitive for ``skill`` at ``target``.

    Args:
        library: the primitive library.
        skill: the skill asking (``grasp``, ``place``).
        primitive: a primitive name, or ``auto`` to choose by context.
        target: what the skill acts on (its surface and size are the context).
        surface: the target's surface class (:func:`skills.surface.target_surface`).

    Returns:
        A fresh stepper over x, y, z, or the library's message when no rule of the
        skill matches the context (the skill fails with ``no_primitive``).

    Raises:
        primitives.errors.UnknownNameError: ``primitive`` names no primitive (a setup
            error: skills check it in ``on_robot_setup``).
    """
    if primitive != "auto":
        dmp = library.primitive(primitive)
    else:
        size = target.size_m
        try:
            dmp = library.select(
                skill,
                PrimitiveContext(
                    surface=surface,
                    surface_height_m=target.table_height_m,
                    object_height_m=float(size[2]),
                    object_size_m=float(np.max(size)),
                ),
            ).dmp
        except NoMatchingPrimitiveError as exc:
            return str(exc)
    return DMPStepper(dmp.subset(_POSITION))


def no_primitive_plan(message: str) -> tuple[Step, ...]:
    """A plan of one phase that fails with ``no_primitive`` and ``message``.

    Args:
        message: the library's explanation (from :func:`choose_motion`).

    Returns:
        The phases to return from ``plan()``.
    """
    return (CheckStep("choose primitive", lambda: message, FailureReason.NO_PRIMITIVE),)
