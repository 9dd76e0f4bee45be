"""Hand motions the skills send: a primitive's approach and a straight move.

``grasp`` and ``place`` approach their point with a primitive, then move the hand in
straight lines (insert, lower, withdraw), and ``retreat`` lifts it straight up.
These are the only two ways a skill builds a follow-motion goal.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from world.wholebody.goals import FollowMotionGoal
from world.wholebody.linear_motion import LinearMotion
from world.wholebody.motion import MotionSource
from world.wholebody.server import WholeBodyServer

__all__ = ("primitive_approach", "straight_move")

FloatArray = NDArray[np.float64]


def primitive_approach(
    motion: MotionSource,
    server: WholeBodyServer,
    goal_world: FloatArray,
    *,
    speed_mps: float,
    min_duration_s: float,
    orientation_world: FloatArray,
    tolerance_m: float,
    use_base: bool = True,
) -> FollowMotionGoal:
    """A primitive's motion from the hand's position now to ``goal_world``.

    The duration follows the distance at ``speed_mps`` (mean speed), never shorter
    than ``min_duration_s``.

    Args:
        motion: the primitive's stepper (x, y, z).
        server: the whole-body server (where the hand is now).
        goal_world: where the grasp point goes, (3,) in the world [m].
        speed_mps: mean hand speed [m/s].
        min_duration_s: shortest duration [s].
        orientation_world: the grasp orientation held on the way (3, 3).
        tolerance_m: success within this distance of the goal [m].
        use_base: let the base join near singularity (eqs. 3-5).

    Returns:
        The goal to send.
    """
    distance = float(np.linalg.norm(goal_world - server.grasp_point_world()))
    return FollowMotionGoal(
        motion=motion,
        goal_world=goal_world,
        duration_s=max(min_duration_s, distance / speed_mps),
        orientation_world=orientation_world,
        tolerance_m=tolerance_m,
        use_base=use_base,
    )


def straight_move(
    goal_world: FloatArray,
    *,
    duration_s: float,
    use_base: bool,
    orientation_world: FloatArray | None = None,
    tolerance_m: float = 0.01,
    timeout_s: float | None = None,
    stop_at_contact_N: float | None = None,
) -> FollowMotionGoal:
    """A straight, minimum-jerk hand move to ``goal_world``.

    Args:
        goal_world: where the grasp point goes, (3,) in the world [m].
        duration_s: the move's duration [s].
        use_base: let the base join near singularity.
        orientation_world: the grasp orientation held (default: the current one).
        tolerance_m: success within this distance of the goal [m].
        timeout_s: sim-time budget [s] (default: the server's).
        stop_at_contact_N: stop (succeeding) once the wrist force has changed by
            this much: a guarded move that ends where what is held touches down [N].

    Returns:
        The goal to send.
    """
    if not (math.isfinite(duration_s) and duration_s > 0.0):
        raise ValueError(f"duration_s must be a positive number, got {duration_s}")
    return FollowMotionGoal(
        motion=LinearMotion(),
        goal_world=goal_world,
        duration_s=duration_s,
        orientation_world=orientation_world,
        tolerance_m=tolerance_m,
        timeout_s=timeout_s,
        use_base=use_base,
        stop_at_contact_N=stop_at_contact_N,
    )
