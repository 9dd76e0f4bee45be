"""How fast the simulated world runs: physics real-time factor and RGB-D frame cost.

Side by side in one process, on one core, best of several repeats:

* physics alone (``mj_step``) for a full scene (robot, dining table, object) in four
  phases of a trial: everything still, the robot driving with the object asleep on
  the table (and the same with sleeping disabled), the object held in the hand while
  the base transports it (and the same at MuJoCo's default 2 ms timestep): the peers
  justify the shipped 5 ms step with sleeping;
* the whole world stack (``Sim.step`` with the HSR drivers and the referee at 100 Hz)
  in the transport phase;
* rendering: one head RGB-D frame (colour + depth pass; 4x anti-aliasing as shipped,
  and without), colour only, segmentation, and what creating a renderer costs;
  building and resetting a scene.

Real-time factor = simulated seconds per wall-clock second.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from typing import Any

from world import HSR, Sim, load_scene_spec
from world.referee import Referee
from world.render import RenderPool
from world.scene.placement import ObjectPlacement

REPEATS = 5
PHASE_STEPS = 400  # 2 s of simulated time at 5 ms
#: A sideways grasp of the salt box 0.12 m from the dining table's edge, from the
#: world tests' IK (tests/world/grasping.py): base pose and arm joints.
GRASP_BASE = {"odom_x": 0.12, "odom_y": -0.078, "odom_t": 0.0}
GRASP_ARM = {
    "arm_lift_joint": 0.15285,
    "arm_flex_joint": -0.29017,
    "arm_roll_joint": 0.0,
    "wrist_flex_joint": -1.28063,
    "wrist_roll_joint": 0.0,
}


def _best(fn: Callable[[], Any], repeats: int = REPEATS) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def _sim(**physics: Any) -> Sim:
    scene = load_scene_spec("dining_table")
    scene = dataclasses.replace(
        scene, physics=dataclasses.replace(scene.physics, **physics)
    )
    return Sim.load(scene, "salt_box")


def _holding(sim: Sim, hsr: HSR) -> None:
    """Grasp and lift the salt box, then start driving the base backwards."""
    sim.reset(
        0, placement=ObjectPlacement(x_from_near_edge_m=0.12, y_m=0.0, yaw_rad=0.0)
    )
    sim.set_robot_configuration({**GRASP_BASE, **GRASP_ARM})
    hsr.open_gripper()
    sim.advance(0.5)
    hsr.grasp()
    sim.advance(1.0)
    hsr.command_joint_positions(
        {**GRASP_ARM, "arm_lift_joint": GRASP_ARM["arm_lift_joint"] + 0.1}
    )
    sim.advance(1.5)
    hsr.command_base_velocity(-0.05, 0.0, 0.1)
    sim.advance(0.5)


def _physics_rtf(sim: Sim) -> float:
    import mujoco  # after world: world selects the headless GL backend first

    m, d = sim.model, sim.data
    return (
        PHASE_STEPS * sim.timestep_s / _best(lambda: mujoco.mj_step(m, d, PHASE_STEPS))
    )


def _contacts_both(sim: Sim) -> bool:
    s = sim.data.sensordata
    left = s[sim.index.sensor_slice(sim.scene.sensors.object_left_finger)][0]
    right = s[sim.index.sensor_slice(sim.scene.sensors.object_right_finger)][0]
    return bool(left > 0 and right > 0)


def _driving(**physics: Any) -> Sim:
    sim = _sim(**physics)
    hsr = HSR(sim)
    sim.reset(0)
    hsr.command_base_velocity(0.1, 0.05, 0.3)
    hsr.command_joint_velocities({"arm_flex_joint": -0.05})
    sim.advance(0.5)
    return sim


def _physics_rows() -> list[tuple[str, float]]:
    rows = []
    sim = _sim()
    HSR(sim)
    sim.reset(0)
    rows.append(("physics: all still, object asleep", _physics_rtf(sim)))
    rows.append(("physics: robot driving, object asleep", _physics_rtf(_driving())))
    rows.append(
        ("  peer: same, sleeping disabled", _physics_rtf(_driving(sleep=False)))
    )
    for label, physics in (
        ("physics: object held, base moving", {}),
        ("  peer: same, 2 ms timestep", {"timestep_s": 0.002}),
    ):
        sim = _sim(**physics)
        hsr = HSR(sim)
        _holding(sim, hsr)
        if not _contacts_both(sim):
            raise RuntimeError(f"{label}: the grasp for the benchmark failed")
        rows.append((label, _physics_rtf(sim)))
    sim = _sim()
    hsr = HSR(sim)
    Referee(sim)
    _holding(sim, hsr)
    wall = _best(lambda: sim.step(PHASE_STEPS))
    rows.append(
        (
            "stack: Sim.step + drivers + referee, held",
            PHASE_STEPS * sim.timestep_s / wall,
        )
    )
    return rows


def _render_rows() -> list[tuple[str, float]]:
    sim = _sim()
    hsr = HSR(sim)
    sim.reset(3)
    hsr.rgbd()  # create the renderer once
    frames = 20
    rgbd = _best(lambda: [hsr.rgbd() for _ in range(frames)]) / frames
    rgb = (
        _best(lambda: [sim.render("head_rgbd_sensor") for _ in range(frames)]) / frames
    )
    seg = (
        _best(
            lambda: [
                sim.render("head_rgbd_sensor", segmentation=True) for _ in range(frames)
            ]
        )
        / frames
    )

    def create() -> None:
        pool = RenderPool(sim.model)
        pool.renderer(640, 480)
        pool.close()

    creation = _best(create, 3)
    fast = _sim(sleep=True)
    fast_spec = dataclasses.replace(
        fast.scene.scene,
        rendering=dataclasses.replace(fast.scene.scene.rendering, msaa_samples=0),
    )
    fast.close()
    fast = Sim.load(fast_spec, "salt_box")
    fast_hsr = HSR(fast)
    fast.reset(3)
    fast_hsr.rgbd()
    no_aa = _best(lambda: [fast_hsr.rgbd() for _ in range(frames)]) / frames
    fast.close()
    build = _best(lambda: _sim().close(), 3)
    reset = _best(lambda: sim.reset(5), 3)
    return [
        ("head RGB-D frame 640x480 (rgb + depth)", rgbd * 1e3),
        ("head RGB frame 640x480", rgb * 1e3),
        ("head segmentation 640x480", seg * 1e3),
        ("  peer: RGB-D frame without anti-aliasing", no_aa * 1e3),
        ("create a 640x480 renderer", creation * 1e3),
        ("build a scene (compose + compile)", build * 1e3),
        ("reset (place, settle 1 s)", reset * 1e3),
    ]


def main() -> None:
    """Print the real-time factors and the rendering costs."""
    physics = _physics_rows()
    base = physics[3][1]
    print(f"{'physics (one core)':46s} {'real-time x':>12s} {'vs held':>8s}")
    for label, rtf in physics:
        print(f"{label:46s} {rtf:12.1f} {rtf / base:8.2f}")
    print()
    render = _render_rows()
    first = render[0][1]
    print(f"{'rendering and setup':46s} {'ms':>12s} {'vs RGB-D':>8s}")
    for label, ms in render:
        print(f"{label:46s} {ms:12.2f} {ms / first:8.2f}")


if __name__ == "__main__":
    main()
