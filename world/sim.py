"""``Sim``: one compiled scene, stepped in sim time with controllers at their rates.

The model is built once; :meth:`Sim.reset` starts a trial: it samples the object's
pose from the seed, rejects interpenetrating poses, puts the robot at the scene's
start pose, lets the object settle, and sets the clock to zero. The same seed gives
the same state bit for bit on one machine.

Controllers (the robot's drivers, the whole-body server, the referee) are objects with
``period_s`` and ``update(time_s)``; :meth:`Sim.step` and :meth:`Sim.advance` call each
one at every physics step whose index is a multiple of its period, before that step.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import Protocol, runtime_checkable

import mujoco
import numpy as np
from numpy.typing import NDArray

from common.timing import whole_steps
from world.errors import ControllerPeriodError, PlacementError, WorldConfigError
from world.joints import ModelIndex
from world.render import RenderPool
from world.robot.names import (
    ARM_JOINTS,
    BASE_JOINTS,
    DISTAL_PAD_OFFSET_RAD,
    FINGER_JOINTS,
    GRIPPER_JOINT,
    HEAD_JOINTS,
    ROBOT_ROOT,
    TORSO_JOINT,
    TORSO_LIFT_RATIO,
)
from world.robot.spec import RobotSpec, load_robot_spec
from world.scene.compose import Scene, build_scene
from world.scene.objects import ObjectSpec, load_object_spec
from world.scene.placement import (
    ObjectPlacement,
    RoomPlacement,
    placement_pose,
    sample_placement,
    sample_room_placements,
)
from world.scene.spec import SceneSpec, load_scene_spec

__all__ = ("Controller", "ResetInfo", "Sim")

#: A contact deeper than this at placement is interpenetration [m].
_PENETRATION_TOL_M = 1e-4


@runtime_checkable
class Controller(Protocol):
    """Anything the Sim calls periodically.

    Contract: ``period_s`` is a positive whole multiple of the physics timestep and
    does not change; ``update(time_s)`` reads sensors and writes commands for the
    next period, without stepping the sim.
    """

    @property
    def period_s(self) -> float:
        """Call period [s]."""
        ...

    def update(self, time_s: float) -> None:
        """Run once at sim time ``time_s`` [s]."""
        ...


@dataclass(frozen=True, slots=True, kw_only=True)
class ResetInfo:
    """What a reset did.

    Attributes:
        seed: the seed given, or the trial seed a spawned stream came from.
        placement: the object's placement in the table frame.
        attempts: poses sampled until one was free of interpenetration.
        object_position_m: the object's position after settling, (3,) [m].
        room_placements: where a room's other objects were released.
    """

    seed: int | None
    placement: ObjectPlacement
    attempts: int
    object_position_m: NDArray[np.float64]
    room_placements: tuple[RoomPlacement, ...] = ()


@dataclass(slots=True)
class _Scheduled:
    controller: Controller
    every: int  # physics steps per call


class Sim:
    """A MuJoCo scene with a fixed timestep, stepped in sim time.

    Args:
        scene: a compiled scene from :func:`world.scene.compose.build_scene`.
    """

    def __init__(self, scene: Scene) -> None:
        self._scene = scene
        self._model = scene.model
        self._data = mujoco.MjData(self._model)
        self._index = ModelIndex(self._model)
        self._dt = float(self._model.opt.timestep)
        self._step_index = 0
        self._controllers: list[_Scheduled] = []
        # What step() iterates: (steps per call, controller), rebuilt on a change.
        self._schedule: tuple[tuple[int, Controller], ...] = ()
        self._reset_hooks: list[Callable[[], None]] = []
        self._render = RenderPool(self._model)
        self._object_joint = f"{scene.object_body}_joint"
        self._object_geoms = self._geoms_of(
            tuple(
                b
                for name in (scene.object_body, *(o.body for o in scene.room_objects))
                for b in self._index.subtree_body_ids(name)
            )
        )
        self._robot_bodies = set(self._index.subtree_body_ids(ROBOT_ROOT))
        self._servo_acts = self._servo_activations()
        self._last_reset: ResetInfo | None = None

    @classmethod
    def load(
        cls,
        scene: str | Path | SceneSpec,
        obj: str | Path | ObjectSpec,
        robot: str | Path | RobotSpec = "hsrb",
    ) -> Sim:
        """Build a Sim from names (``configs/``), paths or specs.

        Raises:
            UnknownNameError: an unknown scene, object or robot name.
            common.ConfigError: a malformed file.
        """
        scene_spec = scene if isinstance(scene, SceneSpec) else load_scene_spec(scene)
        obj_spec = obj if isinstance(obj, ObjectSpec) else load_object_spec(obj)
        robot_spec = robot if isinstance(robot, RobotSpec) else load_robot_spec(robot)
        try:
            return cls(build_scene(scene_spec, obj_spec, robot_spec))
        except WorldConfigError as exc:
            if exc.source is not None:
                raise
            # MuJoCo names no file: name the inputs the model was built from.
            files = [str(x) for x in (scene, obj) if isinstance(x, (str, Path))]
            raise WorldConfigError(
                f"{exc.problem} (built from {' and '.join(files) or 'specs'})",
                fix=exc.fix,
            ) from None

    # ----------------------------------------------------------------- access
    @property
    def scene(self) -> Scene:
        """The compiled scene and its specs."""
        return self._scene

    @property
    def model(self) -> mujoco.MjModel:
        """The MuJoCo model (shared; do not modify during a trial)."""
        return self._model

    @property
    def data(self) -> mujoco.MjData:
        """The MuJoCo state."""
        return self._data

    @property
    def index(self) -> ModelIndex:
        """Name lookups in the model."""
        return self._index

    @property
    def timestep_s(self) -> float:
        """Physics timestep [s]."""
        return self._dt

    @property
    def time_s(self) -> float:
        """Sim time since the last reset [s] (step count times timestep)."""
        return self._step_index * self._dt

    @property
    def step_index(self) -> int:
        """Physics steps since the last reset."""
        return self._step_index

    @property
    def last_reset(self) -> ResetInfo | None:
        """What the last :meth:`reset` did, or ``None`` before the first."""
        return self._last_reset

    @property
    def renderers(self) -> RenderPool:
        """The shared offscreen renderers of this Sim."""
        return self._render

    # ------------------------------------------------------------ controllers
    def steps_for(self, duration_s: float, what: str = "duration") -> int:
        """Number of physics steps in ``duration_s``.

        Raises:
            ControllerPeriodError: the duration is not a whole number of steps.
        """
        steps = whole_steps(duration_s, self._dt)
        if steps is None:
            raise ControllerPeriodError(what, duration_s, self._dt)
        return steps

    def add_controller(self, controller: Controller) -> None:
        """Call ``controller.update`` every ``controller.period_s`` from now on.

        Raises:
            ControllerPeriodError: the period is not a whole multiple of the
                physics timestep (like dm_control's ``_check_timesteps_divisible``).
        """
        every = self.steps_for(
            controller.period_s, f"controller {type(controller).__name__}"
        )
        if any(s.controller is controller for s in self._controllers):
            return
        self._controllers.append(_Scheduled(controller, every))
        self._schedule = tuple((c.every, c.controller) for c in self._controllers)

    def remove_controller(self, controller: Controller) -> None:
        """Stop calling ``controller`` (no error if it was not registered)."""
        self._controllers = [
            s for s in self._controllers if s.controller is not controller
        ]
        self._schedule = tuple((c.every, c.controller) for c in self._controllers)

    def add_reset_hook(self, hook: Callable[[], None]) -> None:
        """Call ``hook()`` at the end of every :meth:`reset` (after settling)."""
        self._reset_hooks.append(hook)

    # --------------------------------------------------------------- stepping
    def step(self, n: int = 1) -> None:
        """Advance ``n`` physics steps, calling controllers that fall due.

        A controller with ``k`` steps per period is called before every step whose
        index is a multiple of ``k`` (index 0 is the first step after a reset).
        """
        end = self._step_index + n
        model, data, dt = self._model, self._data, self._dt
        while self._step_index < end:
            i = self._step_index
            nxt = end
            # The schedule as it is at the top of the step: a controller added or
            # removed by another's update takes effect from the next one.
            for every, controller in self._schedule:
                if i % every == 0:
                    controller.update(i * dt)
                nxt = min(nxt, (i // every + 1) * every)
            mujoco.mj_step(model, data, nxt - i)
            self._step_index = nxt

    def advance(self, duration_s: float) -> None:
        """Advance by ``duration_s`` of sim time [s] (a whole number of steps).

        Raises:
            ControllerPeriodError: the duration is not a whole number of steps.
        """
        self.step(self.steps_for(duration_s))

    def forward(self) -> None:
        """Recompute derived quantities (poses, contacts, sensors) without stepping."""
        mujoco.mj_forward(self._model, self._data)

    # ------------------------------------------------------------------ reset
    def reset(
        self,
        seed: int | np.random.SeedSequence,
        *,
        placement: ObjectPlacement | None = None,
    ) -> ResetInfo:
        """Start a trial: place the object, put the robot at its start, settle.

        Args:
            seed: seeds the placement, an int or a spawned stream
                (``executive.trial.seeds``); the same seed gives the same state.
            placement: use this placement instead of sampling one (still checked
                for interpenetration and settled).

        Returns:
            What was placed where.

        Raises:
            PlacementError: no free pose within ``placement.max_attempts``.
        """
        m, d = self._model, self._data
        spec = self._scene.scene
        rng = np.random.default_rng(seed)
        attempts = 0
        while True:
            attempts += 1
            candidate = placement or sample_placement(rng, spec, self._scene.obj)
            mujoco.mj_resetData(m, d)
            self._put_robot_at_start()
            position = self._put_object(candidate)
            room = self._put_room_objects(rng, position)
            mujoco.mj_forward(m, d)
            if room is not None and not self._object_penetrates():
                break
            if placement is not None or attempts >= spec.placement.max_attempts:
                raise PlacementError(
                    self._scene.obj.name,
                    spec.name,
                    attempts,
                    _seed_of(seed),
                )
        settle = self.steps_for(spec.placement.settle_s, "placement.settle_s")
        mujoco.mj_step(m, d, settle)
        d.time = 0.0
        self._step_index = 0
        mujoco.mj_forward(m, d)
        adr = self._index.qpos_adr(self._object_joint)
        info = ResetInfo(
            seed=_seed_of(seed),
            placement=candidate,
            attempts=attempts,
            object_position_m=d.qpos[adr : adr + 3].copy(),
            room_placements=room or (),
        )
        self._last_reset = info
        for hook in tuple(self._reset_hooks):
            hook()
        return info

    def set_robot_configuration(self, positions: Mapping[str, float]) -> None:
        """Move joints instantly (scenario setup and tests), servo set points too.

        Base joints (``odom_x``, ``odom_y``, ``odom_t``), arm, head and
        ``hand_motor_joint`` may be given; the torso and fingers follow. Every servo
        set point moves to its joint, so the robot holds the new pose; a driver
        that still has a position goal will move towards it again.
        """
        d = self._data
        for name, value in positions.items():
            d.qpos[self._index.qpos_adr(name)] = value
            d.qvel[self._index.qvel_adr(name)] = 0.0
        self._apply_couplings()
        self._sync_servos()
        if GRIPPER_JOINT in positions:
            d.ctrl[self._index.actuator_id(GRIPPER_JOINT)] = positions[GRIPPER_JOINT]
        mujoco.mj_forward(self._model, d)

    def _put_robot_at_start(self) -> None:
        start = self._scene.scene.robot_start
        robot = self._scene.robot
        q: dict[str, float] = dict.fromkeys((*ARM_JOINTS, *HEAD_JOINTS), 0.0)
        q.update(robot.configuration(start.configuration))
        q.update(
            {
                BASE_JOINTS[0]: start.x_m,
                BASE_JOINTS[1]: start.y_m,
                BASE_JOINTS[2]: math.radians(start.yaw_deg),
                HEAD_JOINTS[0]: start.head_pan_rad,
                HEAD_JOINTS[1]: start.head_tilt_rad,
                GRIPPER_JOINT: robot.gripper.angle_for_width(start.gripper_width_m),
            }
        )
        for name, value in q.items():
            self._data.qpos[self._index.qpos_adr(name)] = value
        self._apply_couplings()
        self._sync_servos()
        self._data.ctrl[self._index.actuator_id(GRIPPER_JOINT)] = q[GRIPPER_JOINT]

    def _apply_couplings(self) -> None:
        qpos, ix = self._data.qpos, self._index
        qpos[ix.qpos_adr(TORSO_JOINT)] = (
            TORSO_LIFT_RATIO * qpos[ix.qpos_adr(ARM_JOINTS[0])]
        )
        hand = qpos[ix.qpos_adr(GRIPPER_JOINT)]
        left_prox, left_dist, right_prox, right_dist = FINGER_JOINTS
        for prox, dist in ((left_prox, left_dist), (right_prox, right_dist)):
            qpos[ix.qpos_adr(prox)] = hand
            qpos[ix.qpos_adr(dist)] = -hand + DISTAL_PAD_OFFSET_RAD

    def _sync_servos(self) -> None:
        """Servo set points = current positions, so the robot holds still."""
        for act_adr, qpos_adr in self._servo_acts:
            self._data.act[act_adr] = self._data.qpos[qpos_adr]
        self._data.ctrl[self._servo_ctrl_ids] = 0.0

    def _servo_activations(self) -> list[tuple[int, int]]:
        m = self._model
        pairs = []
        ctrl_ids = []
        for a in range(m.nu):
            if m.actuator_dyntype[a] == mujoco.mjtDyn.mjDYN_INTEGRATOR:
                joint = int(m.actuator_trnid[a, 0])
                pairs.append((int(m.actuator_actadr[a]), int(m.jnt_qposadr[joint])))
                ctrl_ids.append(a)
        self._servo_ctrl_ids = np.array(ctrl_ids, dtype=int)
        return pairs

    def _put_object(self, placement: ObjectPlacement) -> NDArray[np.float64]:
        pos, quat = placement_pose(
            placement,
            self._scene.scene,
            self._scene.T_world_table,
            self._scene.object_bottom_m,
        )
        adr = self._index.qpos_adr(self._object_joint)
        self._data.qpos[adr : adr + 3] = pos
        self._data.qpos[adr + 3 : adr + 7] = quat
        return pos

    def _put_room_objects(
        self, rng: np.random.Generator, object_position: NDArray[np.float64]
    ) -> tuple[RoomPlacement, ...] | None:
        """Place a room's other objects clear of the trial's object (or ``None``)."""
        objects = self._scene.room_objects
        if not objects:
            return ()
        taken = [
            (
                float(object_position[0]),
                float(object_position[1]),
                self._scene.object_radius_m,
            )
        ]
        placed = sample_room_placements(
            rng,
            self._scene.scene,
            objects,
            taken,
            max_attempts=self._scene.scene.placement.max_attempts,
        )
        if placed is None:
            return None
        for p in placed:
            adr = self._index.qpos_adr(f"{p.body}_joint")
            self._data.qpos[adr : adr + 3] = p.position_world_m
            half = 0.5 * p.yaw_rad
            self._data.qpos[adr + 3 : adr + 7] = (
                math.cos(half),
                0.0,
                0.0,
                math.sin(half),
            )
        return placed

    def _geoms_of(self, bodies: tuple[int, ...]) -> frozenset[int]:
        return frozenset(
            g
            for g in range(self._model.ngeom)
            if int(self._model.geom_bodyid[g]) in bodies
        )

    def _object_penetrates(self) -> bool:
        d = self._data
        for i in range(d.ncon):
            c = d.contact[i]
            if (c.geom1 in self._object_geoms) != (c.geom2 in self._object_geoms):
                if c.dist < -_PENETRATION_TOL_M:
                    return True
        return False

    # -------------------------------------------------------------- rendering
    def render(
        self,
        camera: str,
        *,
        width: int = 640,
        height: int = 480,
        depth: bool = False,
        segmentation: bool = False,
    ) -> NDArray[np.generic]:
        """Render one image from a named camera (renderers are reused).

        Returns:
            RGB ``uint8 (height, width, 3)``; with ``depth`` metres ``float32
            (height, width)``; with ``segmentation`` ``int32 (height, width, 2)``
            holding (object id, object type) per pixel.
        """
        return self._render.render(
            self._data,
            camera,
            width=width,
            height=height,
            depth=depth,
            segmentation=segmentation,
        )

    def close(self) -> None:
        """Release the renderers (GL contexts)."""
        self._render.close()

    def __enter__(self) -> Sim:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


def _seed_of(seed: int | np.random.SeedSequence) -> int | None:
    """The int seed behind a reset (a spawned stream's is its parent's)."""
    if isinstance(seed, int):
        return seed
    return seed.entropy if isinstance(seed.entropy, int) else None
