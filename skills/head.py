"""Waiting for the head: settled after a move, or back at a pose.

``detect`` and ``place_on`` point the head, wait until it has settled before
they capture a frame, and point it back before they succeed (the arm's moves
expect it there). Both wait with these two checks, from what the robot senses
(the head joints' encoders) and the sim clock.
"""

from __future__ import annotations

from world import HSR
from world.robot.names import HEAD_JOINTS

__all__ = (
    "HEAD_AT_RAD",
    "HEAD_BACK_WITHIN_S",
    "HEAD_STILL_RADPS",
    "head_at",
    "head_settled",
)

#: The head counts as still below this joint speed [rad/s].
HEAD_STILL_RADPS = 0.02
#: The head counts as at a pose within this of its angles [rad] ...
HEAD_AT_RAD = 0.03
#: ... and a wait for it ends after this long in any case [s].
HEAD_BACK_WITHIN_S = 4.0


def head_settled(
    hsr: HSR, elapsed_s: float, settle_min_s: float, settle_max_s: float
) -> bool:
    """Whether the head has settled ``elapsed_s`` after it was pointed.

    Not before ``settle_min_s``; at ``settle_max_s`` in any case; between them
    once both head joints move slower than :data:`HEAD_STILL_RADPS`.
    """
    if elapsed_s < settle_min_s:
        return False
    if elapsed_s >= settle_max_s:
        return True
    speeds = hsr.joint_velocities(HEAD_JOINTS)
    return bool(max(abs(float(v)) for v in speeds) < HEAD_STILL_RADPS)


def head_at(hsr: HSR, pan_rad: float, tilt_rad: float, elapsed_s: float) -> bool:
    """Whether the head is at (pan, tilt), or has had :data:`HEAD_BACK_WITHIN_S`."""
    if elapsed_s >= HEAD_BACK_WITHIN_S:
        return True
    have = hsr.joint_positions(HEAD_JOINTS)
    return all(
        abs(float(h) - w) < HEAD_AT_RAD
        for h, w in zip(have, (pan_rad, tilt_rad), strict=True)
    )
