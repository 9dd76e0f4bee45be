"""The whole-body server's control tick against mink on the same model.

Lucy's tick is what a follow-motion goal's step computes
(``world.wholebody.follow``), each piece as the executor calls it: the grasp
point's pose and 6x5 arm Jacobian from the joint reading (the compiled chain of
``world.robot.chain``; Pinocchio's own call is timed beside it as the reference),
sigma_min of the position rows, the WDLS solve and the m_cap split with joint
limits (one compiled call; its numpy reference beside it). Beside it, in the same
process, mink (PyPI ``mink``, a QP-based differential IK on MuJoCo) solves the same
step: a frame task on ``grasp_point`` (position cost 1, orientation cost 0.1, the
same weighting) on the same ``hsrb.xml``, with every non-arm DOF frozen, one
control period (10 ms), solver daqp. Both start from the same 200 configurations
around the dining pregrasp with the same target 5 cm ahead.

Also timed: one full ``WholeBodyServer.update`` inside a running simulation (what a
control tick costs the campaign: the safety stop, the pose history, the travel,
the executor's step with its feedback and commands), following a straight line
and following the grasp primitive the trials use (a DMP stepped each period): the
median over one goal's updates, the lowest of three goals (the machine's speed
drifts within seconds, docs/speed.md).

Issue #17's targets: the tick at most 50 us, a server update at most 80 us, and
at least 10x faster than mink's solve in the same run.

    python -m benchmarks wholebody
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np

from common import REPO_ROOT
from primitives import DMPStepper
from primitives.primitive_file import load_primitive
from world import HSR, Sim
from world.robot.chain import SerialChain
from world.robot.kinematics import HSRKinematics
from world.robot.names import ARM_JOINTS, GRASP_SITE, HSRB_MJCF
from world.wholebody._follow_kernel import (
    follow_arithmetic_reference,
    follow_packed,
    pack_constants,
)
from world.wholebody.goals import ArmConfigurationGoal, FollowMotionGoal, GoalState
from world.wholebody.ik import (
    DampingParams,
    WDLSSolver,
)
from world.wholebody.linear_motion import LinearMotion
from world.wholebody.motion import MotionSource
from world.wholebody.server import WholeBodyServer

N_CONFIGS = 200
REPEATS = 5
DT_S = 0.01
PREGRASP = {
    "arm_lift_joint": 0.186,
    "arm_flex_joint": -0.5,
    "arm_roll_joint": 0.0,
    "wrist_flex_joint": -1.07,
    "wrist_roll_joint": 0.0,
}


def _configs(rng: np.random.Generator) -> list[dict[str, float]]:
    out = []
    for _ in range(N_CONFIGS):
        q = {j: v + float(rng.normal(0.0, 0.05)) for j, v in PREGRASP.items()}
        q["arm_lift_joint"] = max(0.0, q["arm_lift_joint"])
        out.append(q)
    return out


def _best_per_call(fn: Callable[[int], Any], n: int) -> float:
    best = float("inf")
    for _ in range(REPEATS):
        start = time.perf_counter()
        for i in range(n):
            fn(i)
        best = min(best, (time.perf_counter() - start) / n)
    return best * 1e6  # [us]


def _lucy(configs: list[dict[str, float]]) -> dict[str, float]:
    kin = HSRKinematics()
    solver = WDLSSolver(
        6,
        len(ARM_JOINTS),
        task_weights=np.array([1, 1, 1, 0.1, 0.1, 0.1], dtype=float),
        damping=DampingParams(lambda_max=0.04, epsilon=0.04),
    )
    lower = np.full(5, -np.inf)
    upper = np.full(5, np.inf)
    vmax = np.array([0.15, 1.0, 1.0, 1.0, 1.0])
    gains = np.array([5.0, 0.15, 2.0, 0.8, 0.06, 0.12, DT_S, 0.005])
    # The fixed arrays packed, as the follow executor calls the kernel.
    scale, sx, sq_inv, lambda_max2, epsilon = solver.kernel_arguments
    constants = pack_constants(lower, upper, vmax, gains, scale, sx, sq_inv)
    frame = np.eye(4)
    zero = np.zeros(3)
    names = kin.joint_names
    readings = [np.array([c.get(j, 0.0) for j in names]) for c in configs]
    qs = [kin.configuration_vector(v) for v in readings]
    poses = [kin.frame_pose(GRASP_SITE, q) for q in qs]
    targets = [T[:3, 3] + np.array([0.05, 0.0, 0.0]) for T in poses]
    jacs = [kin.frame_jacobian(GRASP_SITE, q, ARM_JOINTS) for q in qs]
    held = [T[:3, :3].copy() for T in poses]

    chain = SerialChain(kin, GRASP_SITE, ARM_JOINTS)

    def kinematics(i: int) -> None:
        chain.pose_and_jacobian(readings[i])

    def pinocchio(i: int) -> None:
        # The same pose and Jacobian through Pinocchio (the step before #17's chain).
        q = kin.configuration_vector(readings[i])
        kin.pose_and_jacobian(GRASP_SITE, q, ARM_JOINTS)

    def compiled(i: int) -> None:
        T = poses[i]
        follow_packed(
            jacs[i], T[:3, 3], targets[i], zero, frame, held[i], T[:3, :3], 0.0,
            True, readings[i][3:8], constants, lambda_max2, epsilon,
        )  # fmt: skip

    def numpy_reference(i: int) -> None:
        # The same arithmetic through the numpy functions (the step before #17).
        T = poses[i]
        follow_arithmetic_reference(
            jacs[i], T[:3, 3], targets[i], zero, frame, held[i], T[:3, :3], 0.0,
            True, readings[i][3:8], lower, upper, vmax, gains, solver,
        )  # fmt: skip

    def full(i: int) -> None:
        T, jac = chain.pose_and_jacobian(readings[i])
        follow_packed(
            jac, T[:3, 3], targets[i], zero, frame, held[i], T[:3, :3], 0.0,
            True, readings[i][3:8], constants, lambda_max2, epsilon,
        )  # fmt: skip

    n = len(configs)
    compiled(0)  # compile (or load numba's cache) before timing
    kinematics(0)
    return {
        "kinematics, compiled chain": _best_per_call(kinematics, n),
        "kinematics, Pinocchio (reference)": _best_per_call(pinocchio, n),
        "arithmetic, compiled": _best_per_call(compiled, n),
        "arithmetic, numpy (reference)": _best_per_call(numpy_reference, n),
        "tick total": _best_per_call(full, n),
    }


def _mink(configs: list[dict[str, float]]) -> float:
    import mink

    model = mujoco.MjModel.from_xml_path(str(HSRB_MJCF))
    arm_dofs = [int(model.jnt_dofadr[model.joint(j).id]) for j in ARM_JOINTS]
    frozen = [d for d in range(model.nv) if d not in arm_dofs]
    configuration = mink.Configuration(model)
    task = mink.FrameTask(
        GRASP_SITE, "site", position_cost=1.0, orientation_cost=0.1, lm_damping=1e-3
    )
    freeze = mink.DofFreezingTask(model, dof_indices=frozen)
    qpos = []
    for c in configs:
        q = model.qpos0.copy()
        for name, value in c.items():
            q[model.jnt_qposadr[model.joint(name).id]] = value
        qpos.append(q)
    targets = []
    for q in qpos:
        configuration.update(q)
        T = configuration.get_transform_frame_to_world(GRASP_SITE, "site")
        targets.append(
            mink.SE3.from_rotation_and_translation(
                T.rotation(), T.translation() + np.array([0.05, 0.0, 0.0])
            )
        )

    def step(i: int) -> None:
        configuration.update(qpos[i])
        task.set_target(targets[i])
        mink.solve_ik(
            configuration,
            [task],
            DT_S,
            solver="daqp",
            damping=1e-3,
            constraints=[freeze],
        )

    return _best_per_call(step, len(configs))


def _server_update(primitive: bool) -> float:
    """The median update of one follow goal, the lowest of three goals [us]."""
    return min(_one_goal(primitive) for _ in range(3))


def _one_goal(primitive: bool) -> float:
    sim = Sim.load("dining_table", "noodle_box")
    hsr = HSR(sim)
    server = WholeBodyServer(sim, hsr)
    sim.reset(0)
    server.send_goal(ArmConfigurationGoal(positions=PREGRASP, name="pregrasp"))
    while server.state is GoalState.ACTIVE:
        sim.advance(0.1)
    assert server.feedback is not None
    goal = server.feedback.executed_world + np.array([0.15, 0.0, -0.05])
    motion: MotionSource = LinearMotion()
    if primitive:
        dmp = load_primitive(
            REPO_ROOT / "configs/primitives/sideways_grasp_dining.yaml"
        )
        motion = DMPStepper(dmp.subset(("x", "y", "z")))
    server.send_goal(FollowMotionGoal(motion=motion, goal_world=goal, duration_s=4.0))
    steps = round(server.period_s / sim.timestep_s)
    # The benchmark calls the update itself, once per control period, as the Sim
    # would (left registered, the Sim would run a second update each period).
    sim.remove_controller(server)
    times = []
    while server.state is GoalState.ACTIVE:
        sim.step(steps)
        start = time.perf_counter()
        server.update(sim.time_s)
        times.append(time.perf_counter() - start)
    sim.close()
    return float(np.median(times) * 1e6)


def main() -> None:
    """Print the tick's pieces, mink's solve and the server update, with ratios."""
    rng = np.random.default_rng(0)
    configs = _configs(rng)
    lucy = _lucy(configs)
    mink_us = _mink(configs)
    line_us = _server_update(primitive=False)
    dmp_us = _server_update(primitive=True)
    print(f"per control tick, best of {REPEATS} over {N_CONFIGS} configurations [us]")
    print(f"{'piece':<34} {'lucy':>8}  target")
    for name, value in lucy.items():
        target = "  <= 50" if name == "tick total" else ""
        print(f"{name:<34} {value:>8.1f}{target}")
    print(f"{'mink solve_ik (daqp)':<34} {mink_us:>8.1f}")
    running = "(median of a goal, best of 3)"
    print(f"{'WholeBodyServer.update, line':<34} {line_us:>8.1f}  <= 80 {running}")
    print(f"{'WholeBodyServer.update, primitive':<34} {dmp_us:>8.1f}  {running}")
    print(f"ratio mink / lucy tick total: {mink_us / lucy['tick total']:.1f}x")
    print(
        f"ratio mink / lucy server update: {mink_us / line_us:.1f}x (line), "
        f"{mink_us / dmp_us:.1f}x (primitive); target >= 10x"
    )


if __name__ == "__main__":
    main()
