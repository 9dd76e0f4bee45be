"""Is a grasp-point position reachable? An offline IK check before moving.

The whole-body server asks this before it starts a goal, so an impossible goal
ends at once with ``unreachable`` instead of driving the robot into a limit. The
check iterates the same weighted damped least squares as the controller on the
robot's own kinematic model (no simulation), over the arm joints and, when the
base may join, the base's x and y (the base never rotates during a motion).

Each search is one compiled call (:mod:`world.wholebody._reach_kernel`) on the
grasp point's compiled chain (:mod:`world.robot.chain`);
:meth:`ReachCheck.search_reference` is the same search in numpy and Pinocchio, the
reference the tests compare it with.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from world.robot.chain import SerialChain
from world.robot.kinematics import HSRKinematics
from world.robot.names import ARM_JOINTS, BASE_JOINTS, GRASP_SITE
from world.rotations import rotation_error
from world.wholebody._vector import norm
from world.wholebody.ik import DampingParams, WDLSSolver

__all__ = ("ReachCheck", "ReachResult")

FloatArray = NDArray[np.float64]

#: Orientation rows weigh this much against position rows: the 5-joint arm cannot
#: hold every orientation, and position is what must be reached.
_ORIENTATION_WEIGHT = 0.1
#: Iteration step as a fraction of the full correction (a damped Newton step).
_STEP = 0.5
#: Extra starting points when the search from the current configuration fails: the
#: arm cannot pass from elbow-up (arm above the shoulder) to elbow-down (tipped
#: past horizontal, for low tables) without crossing the stretched singularity,
#: where the iteration stalls, so each branch gets a seed of its own.
_SEEDS: tuple[dict[str, float], ...] = (
    {"arm_lift_joint": 0.2, "arm_flex_joint": -0.3, "wrist_flex_joint": -1.27},
    {"arm_lift_joint": 0.4, "arm_flex_joint": -2.2, "wrist_flex_joint": 0.63},
)


@dataclass(frozen=True, slots=True, kw_only=True)
class ReachResult:
    """The outcome of a reachability check.

    Attributes:
        reachable: whether the position error fell below the tolerance.
        error_m: the remaining position error [m].
        positions: the joint positions found (arm, and base x/y when used).
    """

    reachable: bool
    error_m: float
    positions: Mapping[str, float]


class ReachCheck:
    """Iterative WDLS reachability on the robot's kinematic model.

    Args:
        kinematics: the robot's Pinocchio model.
        limits: position limits (lower, upper) per arm joint [m or rad].
        iterations: WDLS iterations at most.
    """

    def __init__(
        self,
        kinematics: HSRKinematics,
        limits: Mapping[str, tuple[float, float]],
        *,
        iterations: int = 200,
    ) -> None:
        self._kin = kinematics
        self._limits = dict(limits)
        self._iterations = iterations
        self._damping = DampingParams(lambda_max=0.05, epsilon=0.05)
        self._solvers: dict[tuple[str, ...], WDLSSolver] = {}
        self._compiled: dict[tuple[str, ...], tuple[Any, ...]] = {}

    def check(
        self,
        positions: Mapping[str, float],
        goal_world: FloatArray,
        *,
        orientation_world: FloatArray | None,
        use_base: bool,
        tolerance_m: float,
    ) -> ReachResult:
        """Search for joint positions that put the grasp point at ``goal_world``.

        Args:
            positions: the current joint positions (base, arm, head, gripper).
            goal_world: target grasp-point position (3,) [m].
            orientation_world: grasp orientation to hold (3, 3), or ``None``.
            use_base: let the base translate (x, y) too.
            tolerance_m: success threshold on the position error [m].

        Returns:
            Whether it is reachable, the remaining error and the solution.
        """
        best: ReachResult | None = None
        for seed in ({}, *_SEEDS):
            result = self._search(
                {**positions, **seed},
                goal_world,
                orientation_world=orientation_world,
                use_base=use_base,
                tolerance_m=tolerance_m,
            )
            if result.reachable:
                return result
            if best is None or result.error_m < best.error_m:
                best = result
        assert best is not None
        return best

    def _solver(self, joints: Sequence[str]) -> WDLSSolver:
        """The search's WDLS over ``joints``, built once (validation is not free)."""
        key = tuple(joints)
        solver = self._solvers.get(key)
        if solver is None:
            solver = WDLSSolver(
                6,
                len(key),
                task_weights=np.array([1.0, 1.0, 1.0, *([_ORIENTATION_WEIGHT] * 3)]),
                damping=self._damping,
            )
            self._solvers[key] = solver
        return solver

    def _search_arguments(self, joints: tuple[str, ...]) -> tuple[Any, ...]:
        """The compiled search's fixed arguments for ``joints``, built once."""
        cached = self._compiled.get(joints)
        if cached is None:
            kin = self._kin
            bounds = [self._limits.get(name, (-np.inf, np.inf)) for name in joints]
            chain = SerialChain(kin, GRASP_SITE, joints)
            cached = (
                np.array([kin.joint_names.index(name) for name in joints]),
                np.array([b[0] for b in bounds], dtype=np.float64),
                np.array([b[1] for b in bounds], dtype=np.float64),
                chain.kernel_arguments,
                self._solver(joints).kernel_arguments,
            )
            self._compiled[joints] = cached
        return cached

    def _search(
        self,
        positions: Mapping[str, float],
        goal_world: FloatArray,
        *,
        orientation_world: FloatArray | None,
        use_base: bool,
        tolerance_m: float,
    ) -> ReachResult:
        joints = (*BASE_JOINTS[:2], *ARM_JOINTS) if use_base else tuple(ARM_JOINTS)
        moved, lower, upper, chain, solver = self._search_arguments(joints)
        values = self._kin.joint_vector(positions)
        # Imported here: numba takes a while to import (the tree commands do not
        # need it).
        from world.wholebody._reach_kernel import search

        error = search(
            values, moved, lower, upper, np.asarray(goal_world, dtype=np.float64),
            np.eye(3) if orientation_world is None
            else np.ascontiguousarray(orientation_world, dtype=np.float64),
            orientation_world is not None, self._iterations, 0.5 * tolerance_m,
            _STEP, *chain, *solver,
        )  # fmt: skip
        return ReachResult(
            reachable=error < tolerance_m,
            error_m=error,
            positions={
                n: float(values[k]) for n, k in zip(joints, moved.tolist(), strict=True)
            },
        )

    def search_reference(
        self,
        positions: Mapping[str, float],
        goal_world: FloatArray,
        *,
        orientation_world: FloatArray | None,
        use_base: bool,
        tolerance_m: float,
    ) -> ReachResult:
        """One search from ``positions`` in numpy and Pinocchio (the tests' reference).

        The search of :meth:`check` before it was compiled, without the extra
        seeds; the arguments are :meth:`check`'s.
        """
        kin = self._kin
        joints: Sequence[str] = (
            (*BASE_JOINTS[:2], *ARM_JOINTS) if use_base else tuple(ARM_JOINTS)
        )
        # The search's state as one array in the kinematics' joint order (absent
        # joints are 0), without building a dictionary and a configuration by
        # name at every iteration.
        values = kin.joint_vector(positions)
        at = [kin.joint_names.index(name) for name in joints]
        moved = [
            (k, self._limits.get(name)) for k, name in zip(at, joints, strict=True)
        ]
        solver = self._solver(joints)
        goal = np.asarray(goal_world)
        error = np.inf
        for _ in range(self._iterations):
            q = kin.configuration_vector(values)
            # One kinematics pass for the pose and the Jacobian (the same numbers
            # as frame_pose and frame_jacobian, which each ran it).
            T, jac = kin.pose_and_jacobian(GRASP_SITE, q, joints)
            delta = goal - T[:3, 3]
            error = norm(delta)  # np.linalg.norm's value
            if error < 0.5 * tolerance_m:
                break
            rot = np.zeros(3)
            if orientation_world is not None:
                rot = rotation_error(orientation_world, T[:3, :3])
            step = solver.solve(jac, np.concatenate([delta, rot])).qd
            for (k, limits), dq in zip(moved, step.tolist(), strict=True):
                value = float(values[k]) + _STEP * dq
                if limits is not None:
                    value = min(limits[1], max(limits[0], value))
                values[k] = value
        return ReachResult(
            reachable=error < tolerance_m,
            error_m=error,
            positions={n: float(values[k]) for n, k in zip(joints, at, strict=True)},
        )
