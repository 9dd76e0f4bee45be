"""``HSR``: the robot-side interface, what a real HSR's drivers give a program.

Sensing: joint states by name, base odometry, gripper opening, the wrist
force-torque sensor, head RGB-D frames with intrinsics and camera pose (the depth
through the robot file's depth model, :mod:`world.robot.depth_model`), the joints'
servo efforts and the base bumper (what the safety stop reads,
:mod:`world.wholebody.safety`), each finger's contact force against anything
that is not the robot, and the base laser's planar scans
(:mod:`world.robot.laser`). Commands: base velocity in the base frame, arm and
head joint velocities or positions, head pan/tilt, gripper width or grip force.

Nothing here reveals ground truth about objects: that is :class:`world.referee.Referee`.
Constructing an ``HSR`` registers its drivers with the Sim (at the robot file's
``driver_period_s``) and a reset hook that clears all commands and restarts the
sensing streams (the depth and laser noises' generators) from their seed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from world.robot.depth_model import apply_depth_model
from world.robot.drivers import (
    COMMANDABLE_JOINTS,
    BaseDriver,
    FollowingErrorLimit,
    GripperDriver,
    HSRDrivers,
    JointDriver,
)
from world.robot.laser import BaseLaser, LaserScan, LaserSpec
from world.robot.names import (
    ARM_JOINTS,
    BASE_JOINTS,
    CAMERA_BODY,
    CAMERA_NAME,
    FT_FORCE_SENSOR,
    FT_TORQUE_SENSOR,
    GRIPPER_JOINT,
    HEAD_JOINTS,
)
from world.robot.readings import (
    BasePose,
    FingerContactForces,
    JointState,
    RGBDFrame,
    Wrench,
)
from world.robot.spec import RobotSpec

if TYPE_CHECKING:
    # Type-only: importing these at run time would close an import cycle
    # (world.sim and the robot's spec import world.robot and world.wholebody).
    from world.sim import Sim


__all__ = ("HSR",)

#: Joints whose state :meth:`HSR.joint_state` reports (base joints via base_pose).
STATE_JOINTS: tuple[str, ...] = (*ARM_JOINTS, *HEAD_JOINTS, GRIPPER_JOINT)
#: Seed of the sensing stream until :meth:`HSR.seed_sensing` gives another.
DEFAULT_SENSING_SEED = 0
#: Spawn key word that derives the laser noise's stream from the sensing seed
#: (:func:`laser_seed_sequence`); ASCII "lasr", far from the small child indices
#: that ``SeedSequence.spawn`` hands out.
LASER_STREAM_KEY = 0x6C617372


def laser_seed_sequence(seed: np.random.SeedSequence | int) -> np.random.SeedSequence:
    """The laser noise's stream, derived from a sensing seed.

    The seed itself keeps seeding the depth noise exactly as before; the laser's
    stream is the seed's child with :data:`LASER_STREAM_KEY` appended to its spawn
    key, built directly (``seed.spawn`` would advance the caller's child counter).
    So the same seed gives the same laser noise, and neither stream shifts the
    other.

    Args:
        seed: an int >= 0 or a :class:`numpy.random.SeedSequence`.

    Returns:
        The laser stream's seed sequence.
    """
    if isinstance(seed, np.random.SeedSequence):
        return np.random.SeedSequence(
            seed.entropy,
            spawn_key=(*seed.spawn_key, LASER_STREAM_KEY),
            pool_size=seed.pool_size,
        )
    return np.random.SeedSequence(seed, spawn_key=(LASER_STREAM_KEY,))


class HSR:
    """The simulated HSR's drivers and sensors.

    Args:
        sim: the Sim the robot lives in (one ``HSR`` per Sim).
        laser: the base laser's parameters; default :class:`LaserSpec`'s
            (the HSR-B's Hokuyo UST-20LX).
    """

    def __init__(self, sim: Sim, *, laser: LaserSpec | None = None) -> None:
        self._sim = sim
        self._robot: RobotSpec = sim.scene.robot
        ix = sim.index
        self._qpos = {j: ix.qpos_adr(j) for j in (*BASE_JOINTS, *STATE_JOINTS)}
        self._qvel = {j: ix.qvel_adr(j) for j in (*BASE_JOINTS, *STATE_JOINTS)}
        self._base_adr = tuple(self._qpos[j] for j in BASE_JOINTS)
        # Address arrays per joint tuple asked for: one gather per reading, the
        # control loop reads the same few tuples every period.
        self._gather: dict[tuple[str, ...], NDArray[np.intp]] = {}
        self._ft_force = ix.sensor_slice(FT_FORCE_SENSOR)
        self._ft_torque = ix.sensor_slice(FT_TORQUE_SENSOR)
        self._actuators = {j: ix.actuator_id(j) for j in (*ARM_JOINTS, *HEAD_JOINTS)}
        self._effort_gather: dict[tuple[str, ...], NDArray[np.intp]] = {}
        names = sim.scene.sensors
        self._bumper = ix.sensor_slice(names.bumper)
        self._left = ix.sensor_slice(names.left_finger_all)
        self._right = ix.sensor_slice(names.right_finger_all)
        self._between = ix.sensor_slice(names.finger_finger)
        self._camera_body = ix.body_id(CAMERA_BODY)
        cam = self._robot.camera
        self._K = np.array(
            [
                [cam.focal_px, 0.0, 0.5 * (cam.width_px - 1)],
                [0.0, cam.focal_px, 0.5 * (cam.height_px - 1)],
                [0.0, 0.0, 1.0],
            ]
        )
        self._drivers = HSRDrivers(
            BaseDriver(sim, self._robot),
            JointDriver(sim, self._robot),
            GripperDriver(sim, self._robot),
            FollowingErrorLimit(sim, self._robot),
            self._robot.driver_period_s,
        )
        self._laser = BaseLaser(sim.model, laser)
        sim.add_controller(self._drivers)
        sim.add_reset_hook(self._drivers.reset)
        # The sensor noise's own streams (depth, and the laser's derived from the
        # same seed); every reset restarts them from the seed, so a reset and the
        # same commands give the same frames and scans.
        self._sensing_seed: np.random.SeedSequence | int = DEFAULT_SENSING_SEED
        self._sensing_rng = np.random.default_rng(self._sensing_seed)
        self._laser_rng = np.random.default_rng(laser_seed_sequence(self._sensing_seed))
        sim.add_reset_hook(lambda: self.seed_sensing(self._sensing_seed))

    # ---------------------------------------------------------------- specs
    @property
    def spec(self) -> RobotSpec:
        """The robot file: limits, gains, named configurations."""
        return self._robot

    @property
    def commandable_joints(self) -> tuple[str, ...]:
        """Joints that take joint commands (arm and head)."""
        return COMMANDABLE_JOINTS

    def joint_limits(self, joint: str) -> tuple[float, float]:
        """Position limits of a joint [m or rad]."""
        return self._sim.index.joint_range(joint)

    def velocity_limit(self, joint: str) -> float:
        """Commanded speed limit of a base, arm or head joint [m/s or rad/s]."""
        return self._robot.servos[joint].max_velocity

    def configuration(self, name: str) -> Mapping[str, float]:
        """A named configuration of the robot file (``neutral``, ``go``, ...)."""
        return self._robot.configuration(name)

    # -------------------------------------------------------------- sensing
    @property
    def time_s(self) -> float:
        """Sim time [s]."""
        return self._sim.time_s

    def joint_state(self, names: Sequence[str] = STATE_JOINTS) -> JointState:
        """Positions and velocities of the named joints.

        Raises:
            KeyError: a name that is not an arm, head or gripper joint.
        """
        d = self._sim.data
        return JointState(
            time_s=self._sim.time_s,
            positions={n: float(d.qpos[self._qpos[n]]) for n in names},
            velocities={n: float(d.qvel[self._qvel[n]]) for n in names},
        )

    def joint_positions(self, names: Sequence[str] = ARM_JOINTS) -> NDArray[np.float64]:
        """Positions of the named joints in the given order [m or rad], (n,).

        The base's joints (``odom_x``, ``odom_y``, ``odom_t``) are odometry.

        Raises:
            KeyError: a name that is not a base, arm, head or gripper joint.
        """
        key = tuple(names)
        index = self._gather.get(key)
        if index is None:
            index = np.array([self._qpos[n] for n in key], dtype=np.intp)
            self._gather[key] = index
        positions: NDArray[np.float64] = self._sim.data.qpos[index]
        return positions

    def joint_velocities(
        self, names: Sequence[str] = ARM_JOINTS
    ) -> NDArray[np.float64]:
        """Velocities of the named joints in the given order [m/s or rad/s], (n,)."""
        d = self._sim.data
        return np.array([d.qvel[self._qvel[n]] for n in names])

    def base_pose(self) -> BasePose:
        """Odometry: base position and heading in the world frame."""
        q = self._sim.data.qpos
        x, y, t = self._base_adr
        return BasePose(x_m=float(q[x]), y_m=float(q[y]), yaw_rad=float(q[t]))

    def base_velocity(self) -> NDArray[np.float64]:
        """Measured base velocity (vx [m/s], vy [m/s], wz [rad/s]) in the base frame."""
        d = self._sim.data
        vx, vy, wz = (float(d.qvel[self._qvel[j]]) for j in BASE_JOINTS)
        yaw = float(d.qpos[self._qpos[BASE_JOINTS[2]]])
        c, s = math.cos(yaw), math.sin(yaw)
        return np.array([c * vx + s * vy, -s * vx + c * vy, wz])

    def gripper_width_m(self) -> float:
        """Opening between the fingertips from the motor angle [m].

        ``width = 2 * 0.070 * sin(q) + 2 * 0.002194`` (``hrh_gripper_distance``).
        """
        g = self._robot.gripper
        q = float(self._sim.data.qpos[self._qpos[GRIPPER_JOINT]])
        return 2.0 * g.proximal_length_m * math.sin(q) + 2.0 * g.tip_offset_m

    def wrist_force_N(self) -> NDArray[np.float64]:
        """The wrist sensor's force alone, (3,) [N] (what :meth:`wrist_wrench` has)."""
        force: NDArray[np.float64] = self._sim.data.sensordata[self._ft_force].copy()
        return force

    def wrist_wrench(self) -> Wrench:
        """The wrist force-torque sensor, in ``wrist_ft_sensor_frame``."""
        s = self._sim.data.sensordata
        return Wrench(
            time_s=self._sim.time_s,
            force_N=s[self._ft_force].copy(),
            torque_Nm=s[self._ft_torque].copy(),
        )

    def finger_contact_forces(self) -> FingerContactForces:
        """Contact force on each finger from anything that is not the robot."""
        s = self._sim.data.sensordata
        left, right, between = s[self._left], s[self._right], s[self._between]
        # A finger-finger contact is reported by both finger sensors, with opposite
        # force signs in the two; remove it from each.
        left_force = left[1:4] - between[1:4]
        right_force = right[1:4] + between[1:4]
        return FingerContactForces(
            time_s=self._sim.time_s,
            left_N=float(np.linalg.norm(left_force)),
            right_N=float(np.linalg.norm(right_force)),
            left_count=int(left[0] - between[0]),
            right_count=int(right[0] - between[0]),
        )

    def joint_efforts(self, names: Sequence[str] = ARM_JOINTS) -> dict[str, float]:
        """What each joint's servo pushes with now [N for the lift, N m otherwise].

        The HSR's joints report their effort; with the robot's own gravity model
        subtracted (the simulated servos carry it in their gravity compensation),
        what is left is the load the servo works against: a held object, the arm's
        inertia when it accelerates, and anything it presses on.

        Args:
            names: arm or head joints.

        Returns:
            Joint name -> servo effort.
        """
        force = self._sim.data.actuator_force
        return {j: float(force[self._actuators[j]]) for j in names}

    def safety_readings(self, effort_joints: Sequence[str]) -> list[float]:
        """The wrist force, the named joints' efforts and the bumper force, at once.

        What :meth:`wrist_force_N`, :meth:`joint_efforts` and :meth:`bumper_force_N`
        give, the same values, in one read for a monitor that watches them every
        control period.

        Args:
            effort_joints: arm or head joints.

        Returns:
            ``[fx, fy, fz]`` of the wrist sensor [N], then one effort per joint of
            ``effort_joints`` [N or N m], then the bumper's force [N].
        """
        key = tuple(effort_joints)
        index = self._effort_gather.get(key)
        if index is None:
            index = np.array([self._actuators[j] for j in key], dtype=np.intp)
            self._effort_gather[key] = index
        data = self._sim.data
        s = data.sensordata
        values: list[float] = s[self._ft_force].tolist()
        values += data.actuator_force[index].tolist()
        _, b1, b2, b3 = s[self._bumper].tolist()
        values.append(math.sqrt(b1 * b1 + b2 * b2 + b3 * b3))
        return values

    def bumper_force_N(self) -> float:
        """Force on the base's bumper ring [N] (0 when nothing touches it)."""
        s = self._sim.data.sensordata[self._bumper]
        return math.sqrt(float(s[1] * s[1] + s[2] * s[2] + s[3] * s[3]))

    @property
    def camera_intrinsics(self) -> NDArray[np.float64]:
        """Head camera K (3, 3) [px]."""
        return self._K.copy()

    def camera_pose(self) -> NDArray[np.float64]:
        """``T_world_camera`` of the head camera's optical frame, (4, 4)."""
        d = self._sim.data
        T = np.eye(4)
        T[:3, :3] = d.xmat[self._camera_body].reshape(3, 3)
        T[:3, 3] = d.xpos[self._camera_body]
        return T

    def seed_sensing(self, seed: np.random.SeedSequence | int) -> None:
        """Restart the sensing streams (the depth and laser noise) from ``seed``.

        Until called, the streams start from :data:`DEFAULT_SENSING_SEED`; each
        :meth:`world.Sim.reset` restarts them from the last seed given. A trial
        passes a stream spawned from its seed (``executive.trial.seeds``). The
        depth noise draws from ``seed`` itself, the laser noise from a stream
        derived from it (:func:`laser_seed_sequence`), so scans do not shift the
        depth noise and frames do not shift the laser's.

        Args:
            seed: an int >= 0 or a spawned :class:`numpy.random.SeedSequence`.
        """
        self._sensing_seed = seed
        self._sensing_rng = np.random.default_rng(seed)
        self._laser_rng = np.random.default_rng(laser_seed_sequence(seed))
        self._last_laser: LaserScan | None = None

    def rgbd(self) -> RGBDFrame:
        """Capture one head RGB-D frame (renders the current state).

        The depth is what the robot file's sensor reports: the range limits and,
        when ``camera.depth_model`` is enabled, its noise, disparity steps and
        holes, drawn from the sensing stream (:meth:`seed_sensing`).
        """
        cam = self._robot.camera
        rgb, rendered = self._sim.renderers.render_rgbd(
            self._sim.data, CAMERA_NAME, width=cam.width_px, height=cam.height_px
        )
        depth = apply_depth_model(
            rendered,
            self._K,
            cam.depth_model,
            self._sensing_rng,
            depth_range_m=cam.depth_range_m,
        )
        return RGBDFrame(
            time_s=self._sim.time_s,
            rgb=rgb,
            depth_m=depth,
            K=self._K.copy(),
            T_world_camera=self.camera_pose(),
        )

    @property
    def laser_spec(self) -> LaserSpec:
        """What the base laser measures (beams, angles, ranges, noise)."""
        return self._laser.spec

    def laser_scan(self) -> LaserScan:
        """One scan of the base laser range finder in the current state.

        Level beams from ``base_range_sensor_link`` over the laser's angle span
        about the base's heading; the robot's own links never return a beam, and
        ranges without a return are ``inf`` (:class:`world.robot.laser.LaserScan`).
        The range noise is drawn from the laser's sensing stream
        (:meth:`seed_sensing`).
        """
        scan = self._laser.scan(
            self._sim.data, self._laser_rng, time_s=self._sim.time_s
        )
        self._last_laser = scan
        return scan

    @property
    def last_laser_scan(self) -> LaserScan | None:
        """The latest scan :meth:`laser_scan` returned, or ``None`` since a restart.

        What a recorder logs without drawing laser noise of its own, which would
        shift the robot's next scans.
        """
        return self._last_laser

    # ------------------------------------------------------------- commands
    def command_base_velocity(
        self, vx_mps: float, vy_mps: float, wz_radps: float
    ) -> None:
        """Drive the base: velocity in the base frame (x forward, y left, yaw rate).

        Clipped to the speed limits; the base follows within the acceleration
        limits (``configs/robots/hsrb.yaml``, ``base``).
        """
        self._drivers.base.command(vx_mps, vy_mps, wz_radps)

    def stop_base(self) -> None:
        """Command zero base velocity (the base decelerates within its limits)."""
        self._drivers.base.command(0.0, 0.0, 0.0)

    def base_velocity_command(self) -> NDArray[np.float64]:
        """The current (clipped) base velocity command (vx, vy, wz)."""
        return self._drivers.base.target

    def command_joint_velocities(self, velocities: Mapping[str, float]) -> None:
        """Velocity commands for arm or head joints [m/s or rad/s], by name.

        Each is clipped to the joint's speed limit; a joint reaching its position
        limit stops there. Joints not named keep their previous command.
        """
        self._drivers.joints.command_velocities(velocities)

    def command_arm_velocities(self, velocities: NDArray[np.float64]) -> None:
        """Velocity commands for all the arm's joints, in the order of ``ARM_JOINTS``.

        :meth:`command_joint_velocities` for the arm, from an array.

        Args:
            velocities: ``(len(ARM_JOINTS),)`` [m/s or rad/s].
        """
        self._drivers.joints.command_arm_velocities(velocities)

    def command_joint_positions(self, positions: Mapping[str, float]) -> None:
        """Position targets for arm or head joints [m or rad], by name.

        Each joint moves towards its target at up to its speed limit and holds it.
        """
        self._drivers.joints.command_positions(positions)

    def command_configuration(self, name: str) -> None:
        """Move the arm (and head, if given) to a named configuration."""
        self.command_joint_positions(
            {k: v for k, v in self.configuration(name).items() if k != GRIPPER_JOINT}
        )

    def command_head(self, pan_rad: float, tilt_rad: float) -> None:
        """Point the head (negative tilt looks down) [rad]."""
        self.command_joint_positions(
            {HEAD_JOINTS[0]: pan_rad, HEAD_JOINTS[1]: tilt_rad}
        )

    def hold(self) -> None:
        """Stop now (a safety stop).

        The base stops without its ramp and every base, arm and head servo holds
        the position it has at this instant. The gripper keeps its command.
        """
        self._drivers.hold()

    def open_gripper(self) -> None:
        """Open the gripper fully."""
        self.command_gripper_width(self._robot.gripper.proximal_length_m * 2.0 + 1.0)

    def command_gripper_width(self, width_m: float) -> None:
        """Move the fingertips to ``width_m`` apart [m] (within the motor limits)."""
        self._drivers.gripper.command_width(width_m)

    def grasp(self, effort_N: float | None = None) -> None:
        """Close the gripper and hold a grip force per finger [N].

        Args:
            effort_N: grip force; default ``gripper.default_effort_N`` of the robot
                file. The motor's torque limit bounds it.
        """
        effort = self._robot.gripper.default_effort_N if effort_N is None else effort_N
        self._drivers.gripper.command_effort(effort)
