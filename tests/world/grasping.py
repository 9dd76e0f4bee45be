"""Test helpers: plan a sideways grasp with a small IK, then drive the robot through it.

The robot is driven only through ``HSR`` commands (base velocity, joint positions,
gripper): nothing is teleported. The whole-body server does not exist at this layer,
so the hand is placed by joint commands computed with ``HSRKinematics`` and a damped
least-squares IK over the base's forward axis and the five arm joints.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from world import ARM_JOINTS, GRASP_SITE, HSR, HSRKinematics, Sim
from world.referee import Referee
from world.scene.placement import ObjectPlacement
from world.scene.shapes import Primitive, expand_shape, lowest_point_m

#: Opening the fingers need beyond the object to close around it [m].
FIT_MARGIN_M = 0.012
#: Gripper opening, fully open [m] (facts: max_width 0.1368).
MAX_OPENING_M = 0.1368
#: Grasp point at least this far above the table top: the wrist housing reaches
#: 0.0195 m below the grasp point in a sideways grasp [m].
MIN_GRASP_HEIGHT_M = 0.022
#: Deepest grasp point behind the object's near face: the palm is 0.065 m behind
#: the grasp point and must stay 0.01 m clear of the object [m].
MAX_DEPTH_BEHIND_FACE_M = 0.055
#: Shoulder offset: the arm is mounted 0.078 m left of the base axis [m].
SHOULDER_Y_M = 0.078
#: Where test objects stand: depth from the near edge of the table [m].
TEST_DEPTH_M = 0.12
#: Pre-grasp: the base stands this much further back before the approach [m].
APPROACH_M = 0.10
#: IK converged below this pose error (position [m] + rotation [rad]).
IK_TOL = 1e-6
#: Base pose goal reached below this position error [m].
BASE_TOL_M = 0.002

#: Sideways grasp orientation in the world: palm z (approach) along +x, palm x up.
R_SIDEWAYS: NDArray[np.float64] = np.column_stack(
    [[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]]
)


@dataclass(frozen=True)
class ObjectGeometry:
    """Extents of an object standing at a yaw, in the world axes [m]."""

    across_m: float  # along world y: between the fingers
    depth_m: float  # along world x: along the approach
    bottom_m: float  # lowest point in the object frame
    top_m: float  # highest point in the object frame


def geometry(obj_name: str, sim: Sim, yaw_rad: float) -> ObjectGeometry:
    """Bounding extents of the object at ``yaw_rad`` (exact for the primitives used)."""
    parts = expand_shape(sim.scene.obj.shape)
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    xs, ys = [], []
    for p in parts:
        corners = _corners(p)
        for x, y in corners:
            xs.append(c * x - s * y)
            ys.append(s * x + c * y)
    flipped = tuple(replace(p, pos=(p.pos[0], p.pos[1], -p.pos[2])) for p in parts)
    return ObjectGeometry(
        across_m=max(ys) - min(ys),
        depth_m=max(xs) - min(xs),
        bottom_m=lowest_point_m(parts),
        top_m=-lowest_point_m(flipped),
    )


def _corners(p: Primitive) -> list[tuple[float, float]]:
    R = _quat_mat(p.quat)
    if p.type == "box":
        pts = [
            R @ np.array([sx * p.size[0], sy * p.size[1], sz * p.size[2]])
            for sx in (-1, 1)
            for sy in (-1, 1)
            for sz in (-1, 1)
        ]
    else:  # cylinder or sphere: a horizontal circle of the radius bounds it
        r = p.size[0]
        pts = [
            np.array([r * math.cos(a), r * math.sin(a), 0.0])
            for a in np.linspace(0, 2 * math.pi, 73)
        ]
    return [(p.pos[0] + q[0], p.pos[1] + q[1]) for q in pts]


def _quat_mat(q: tuple[float, float, float, float]) -> NDArray[np.float64]:
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def grasp_yaw(sim: Sim) -> float:
    """Yaw that puts the object's narrower horizontal side between the fingers."""
    at0 = geometry(sim.scene.obj.name, sim, 0.0)
    return 0.0 if at0.across_m <= at0.depth_m + 1e-9 else math.pi / 2


def fits_gripper(sim: Sim) -> bool:
    """Whether a correct sideways grasp is possible: the object fits the opening."""
    g = geometry(sim.scene.obj.name, sim, grasp_yaw(sim))
    return g.across_m + FIT_MARGIN_M <= MAX_OPENING_M


def correct_grasp_point(
    sim: Sim, object_position: NDArray[np.float64], yaw: float
) -> NDArray[np.float64]:
    """Grasp point of a correct sideways grasp: the object's middle, within reach.

    Mid-height (but high enough for the hand to clear the table) and the object's
    centre along the approach (but not so deep that the palm hits the object).
    """
    g = geometry(sim.scene.obj.name, sim, yaw)
    z = object_position[2] + 0.5 * (g.bottom_m + g.top_m)
    z = max(z, sim.scene.table_top_z_m + MIN_GRASP_HEIGHT_M)
    x = min(
        object_position[0],
        object_position[0] - 0.5 * g.depth_m + MAX_DEPTH_BEHIND_FACE_M,
    )
    return np.array([x, object_position[1], z])


def solve_ik(
    kin: HSRKinematics,
    target: NDArray[np.float64],
    seed: dict[str, float],
    base_y: float,
    limits: dict[str, tuple[float, float]],
    *,
    iterations: int = 300,
) -> tuple[dict[str, float], float]:
    """Damped least squares for the grasp site at ``target`` with ``R_SIDEWAYS``.

    Free variables: ``odom_x`` and the five arm joints (``odom_y`` fixed, yaw 0).

    Returns:
        ``(configuration with odom_x, odom_y, odom_t and the arm joints, error)``.
    """
    joints = ["odom_x", *ARM_JOINTS]
    q = dict(seed)
    q.update({"odom_y": base_y, "odom_t": 0.0})
    error = math.inf
    for _ in range(iterations):
        config = kin.configuration(q)
        T = kin.frame_pose(GRASP_SITE, config)
        R = T[:3, :3]
        e_rot = 0.5 * sum(np.cross(R[:, i], R_SIDEWAYS[:, i]) for i in range(3))
        e = np.concatenate([target - T[:3, 3], e_rot])
        error = float(np.linalg.norm(e))
        if error < IK_TOL:
            break
        J = kin.frame_jacobian(GRASP_SITE, config, joints)
        dq = J.T @ np.linalg.solve(J @ J.T + 1e-6 * np.eye(6), e)
        for k, name in enumerate(joints):
            low, high = limits.get(name, (-math.inf, math.inf))
            q[name] = float(np.clip(q[name] + dq[k], low, high))
    return q, error


@dataclass(frozen=True)
class HoldResult:
    """What happened in a grasp-and-transport run."""

    held_after_lift: bool
    held_after_transport: bool
    height_after_transport_m: float
    slip_m: float  # change of the object position in the grasp frame, during transport
    max_table_force_approach_N: float
    width_m: float
    ik_error: float


def _rel(sim: Sim, site: int, body: int) -> NDArray[np.float64]:
    d = sim.data
    R = d.site_xmat[site].reshape(3, 3)
    return np.asarray(R.T @ (d.xpos[body] - d.site_xpos[site]))


def drive_base_to(
    sim: Sim, hsr: HSR, x: float, y: float, *, timeout_s: float = 20.0
) -> None:
    """P-control the base (yaw 0) to ``(x, y)`` with base velocity commands."""
    end = sim.time_s + timeout_s
    while sim.time_s < end:
        pose = hsr.base_pose()
        ex, ey = x - pose.x_m, y - pose.y_m
        if (
            math.hypot(ex, ey) < BASE_TOL_M
            and np.linalg.norm(hsr.base_velocity()) < 0.005
        ):
            break
        c, s = math.cos(pose.yaw_rad), math.sin(pose.yaw_rad)
        gain = 1.5
        hsr.command_base_velocity(
            gain * (c * ex + s * ey), gain * (-s * ex + c * ey), -gain * pose.yaw_rad
        )
        sim.advance(0.01)
    hsr.stop_base()


def wait_joints(
    sim: Sim,
    hsr: HSR,
    targets: dict[str, float],
    *,
    tol: float = 1e-3,
    timeout_s: float = 10.0,
) -> None:
    """Advance until the arm joints are within ``tol`` of ``targets``."""
    names = tuple(targets)
    goal = np.array([targets[n] for n in names])
    end = sim.time_s + timeout_s
    while sim.time_s < end and np.max(np.abs(hsr.joint_positions(names) - goal)) > tol:
        sim.advance(0.05)


def hold_test(
    sim: Sim,
    hsr: HSR,
    referee: Referee,
    kin: HSRKinematics,
    *,
    seed: int = 0,
    offset_m: tuple[float, float, float] = (0.0, 0.0, 0.0),
    effort_N: float | None = None,
) -> HoldResult:
    """Place the object, grasp it sideways, lift it 0.10 m, transport it for 10 s.

    Args:
        offset_m: error added to the correct grasp point (world x, y, z) [m].
    """
    yaw = grasp_yaw(sim)
    info = sim.reset(
        seed,
        placement=ObjectPlacement(
            x_from_near_edge_m=TEST_DEPTH_M, y_m=0.0, yaw_rad=yaw
        ),
    )
    target = correct_grasp_point(sim, info.object_position_m, yaw) + np.asarray(
        offset_m
    )
    limits = {j: hsr.joint_limits(j) for j in ARM_JOINTS}
    seed_q = dict(hsr.configuration(sim.scene.scene.pregrasp_configuration))
    seed_q["odom_x"] = target[0] - (0.45 if sim.scene.table_top_z_m > 0.6 else 0.66)
    q, error = solve_ik(kin, target, seed_q, target[1] - SHOULDER_Y_M, limits)
    arm = {j: q[j] for j in ARM_JOINTS}

    hsr.open_gripper()
    drive_base_to(sim, hsr, q["odom_x"] - APPROACH_M, q["odom_y"])
    # Raise the hand above the table first: from 'go' (hand at 0.67 m) a straight
    # joint-space move would sweep the fingers through the table's edge.
    high = {
        "arm_lift_joint": min(arm["arm_lift_joint"] + 0.15, limits["arm_lift_joint"][1])
    }
    hsr.command_joint_positions(high)
    wait_joints(sim, hsr, high)
    hsr.command_joint_positions({**arm, **high})
    wait_joints(sim, hsr, {**arm, **high})
    hsr.command_joint_positions(arm)
    wait_joints(sim, hsr, arm)
    drive_base_to(sim, hsr, q["odom_x"], q["odom_y"])
    sim.advance(0.3)
    approach_force = referee.max_robot_table_force_N

    hsr.grasp(effort_N)
    sim.advance(1.0)
    lifted = dict(arm)
    lifted["arm_lift_joint"] += 0.10
    hsr.command_joint_positions(lifted)
    wait_joints(sim, hsr, lifted)
    sim.advance(0.5)
    held_after_lift = referee.object_held()

    site = sim.index.site_id(GRASP_SITE)
    body = sim.index.body_id(sim.scene.object_body)
    before = _rel(sim, site, body)
    for command, duration in (
        ((-0.2, 0.0, 0.0), 3.0),
        ((0.0, 0.0, 0.8), 3.0),
        ((0.0, 0.15, 0.0), 2.0),
        ((0.0, 0.0, 0.0), 2.0),
    ):
        hsr.command_base_velocity(*command)
        sim.advance(duration)
    after = _rel(sim, site, body)
    return HoldResult(
        held_after_lift=held_after_lift,
        held_after_transport=referee.object_held(),
        height_after_transport_m=referee.object_height_m(),
        slip_m=float(np.linalg.norm(after - before)),
        max_table_force_approach_N=approach_force,
        width_m=hsr.gripper_width_m(),
        ik_error=error,
    )


def look_at(
    kin: HSRKinematics,
    base: dict[str, float],
    arm: dict[str, float],
    target: NDArray[np.float64],
) -> tuple[float, float]:
    """Head pan and tilt that put ``target`` on the camera's optical axis [rad]."""
    pan, tilt = 0.0, 0.0
    for _ in range(50):
        q = kin.configuration(
            {**base, **arm, "head_pan_joint": pan, "head_tilt_joint": tilt}
        )
        T = kin.frame_pose("head_rgbd_sensor", q)
        p = T[:3, :3].T @ (target - T[:3, 3])  # target in the optical frame
        if math.hypot(p[0], p[1]) < 1e-6 * p[2]:
            break
        pan -= math.atan2(p[0], p[2])  # x right: pan (about up) turns left for +x
        tilt -= math.atan2(p[1], p[2])  # y down: tilt (about -y) looks down for +y
    return pan, tilt
