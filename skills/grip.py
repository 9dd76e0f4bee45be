"""Does the gripper hold something? Judged from what the gripper senses.

A closed gripper holds nothing (its opening below ``min_width_m``), and a held
object presses on both fingers (each contact force at least ``min_contact_N``).
``grasp`` checks it after closing, ``place`` before releasing and the
``object_held`` condition whenever it is ticked: one check, written here.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

__all__ = ("grip_problem",)

if TYPE_CHECKING:
    from world.robot.hsr import HSR


def grip_problem(hsr: HSR, *, min_width_m: float, min_contact_N: float) -> str | None:
    """Why the gripper does not hold something now, or ``None`` when it does.

    Args:
        hsr: the robot (its gripper opening and finger contact forces).
        min_width_m: an opening below this holds nothing [m].
        min_contact_N: each finger must press with at least this force [N].

    Returns:
        One sentence with the sensed facts, or ``None``.
    """
    width = hsr.gripper_width_m()
    if width < min_width_m:
        return f"gripper closed to {width * 1000:.1f} mm"
    forces = hsr.finger_contact_forces()
    if min(forces.left_N, forces.right_N) < min_contact_N:
        return (
            f"finger forces {forces.left_N:.2f} N / {forces.right_N:.2f} N at "
            f"{width * 1000:.1f} mm (need {min_contact_N:.2f} N on both)"
        )
    return None
