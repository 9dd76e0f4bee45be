"""Compose a room, a table, the objects and the robot into one MuJoCo model.

:func:`compose_spec` starts from the robot file (``world/assets/hsrb/hsrb.xml``),
writes the robot file's servo gains into its actuators, then adds the floor, the
lights, the table (and obstacles), a room's furniture and walls, the trial's
object and a room's other objects, the overview camera and the contact sensors
with :class:`mujoco.MjSpec`. :func:`build_scene` compiles it once; trials
then reset the same model (:class:`world.sim.Sim`).

Contact parameters of the object (which wins every contact it is in, by geom
priority) are :data:`OBJECT_SOLIMP` and a solref time constant of
``OBJECT_SOLREF_TIMESTEPS`` physics steps; docs/world.md says why. A soft object
(``softness`` in its file) gets a compliant contact instead:
:func:`soft_contact_solref` and :data:`SOFT_OBJECT_SOLIMP`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from world.errors import WorldConfigError
from world.robot.names import (
    ARM_JOINTS,
    BASE_JOINTS,
    BUMPER_GEOM,
    CAMERA_NAME,
    GRIPPER_JOINT,
    HEAD_JOINTS,
    HSRB_MJCF,
    LEFT_FINGER_ROOT,
    RIGHT_FINGER_ROOT,
    ROBOT_ROOT,
)
from world.robot.spec import RobotSpec
from world.scene.objects import ObjectSpec, SoftnessSpec
from world.scene.shapes import (
    Primitive,
    expand_shape,
    lowest_point_m,
    primitive_volume_m3,
)
from world.scene.spec import RoomObjectSpec, SceneSpec

__all__ = (
    "OBJECT_SOLIMP",
    "OBJECT_SOLREF_TIMESTEPS",
    "SOFT_IMPEDANCE",
    "SOFT_OBJECT_SOLIMP",
    "RoomObject",
    "Scene",
    "SensorNames",
    "add_object",
    "build_scene",
    "compile_scene",
    "compose_spec",
    "scene_mjcf",
    "soft_contact_solref",
)

#: Object contact impedance (d0, dwidth, width, midpoint, power): stiff from the first
#: 0.5 mm of penetration, so a light object squeezed by the fingers barely sinks in.
OBJECT_SOLIMP: tuple[float, float, float, float, float] = (0.9, 0.95, 0.001, 0.5, 2.0)
#: Object contact solref time constant in physics steps: 2 is MuJoCo's stiffest stable
#: setting (a shorter one is clamped to 2 * timestep).
OBJECT_SOLREF_TIMESTEPS = 2.0
#: Impedance d of a soft object's contacts, the same at every depth: the solver
#: meets a share d of a load at once and the spring takes the rest as it sinks in,
#: so the static stiffness is set by the spring alone (:func:`soft_contact_solref`).
#: 0.95 is the rigid objects' impedance beyond 1 mm, which held every object.
SOFT_IMPEDANCE = 0.95
#: Soft object contact impedance (d0, dwidth, width, midpoint, power): constant, so
#: the force grows linearly with the depth (the width does not matter then).
SOFT_OBJECT_SOLIMP: tuple[float, float, float, float, float] = (
    SOFT_IMPEDANCE,
    SOFT_IMPEDANCE,
    0.001,
    0.5,
    2.0,
)
#: The base's own body: its geoms (the bumper ring, the laser housing) touching
#: anything is a navigation collision.
BASE_BODY = "base_link"
#: Contact bits (docs/world.md): static environment and objects collide with all.
_ENV_CONTYPE = 1
_ENV_CONAFFINITY = 1
#: Object geoms outrank robot and table geoms, so their friction and solver
#: parameters apply to every object contact.
_OBJECT_PRIORITY = 1

_GEOM = {
    "box": mujoco.mjtGeom.mjGEOM_BOX,
    "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
    "sphere": mujoco.mjtGeom.mjGEOM_SPHERE,
}
_INTEGRATORS = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
}
_SOLVERS = {
    "newton": mujoco.mjtSolver.mjSOL_NEWTON,
    "cg": mujoco.mjtSolver.mjSOL_CG,
    "pgs": mujoco.mjtSolver.mjSOL_PGS,
}
_CONES = {
    "pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL,
    "elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC,
}


@dataclass(frozen=True, slots=True, kw_only=True)
class SensorNames:
    """Names of the contact sensors a scene adds (each reports count + net force).

    Attributes:
        robot_table: the whole robot against the table.
        robot_floor: the whole robot against the floor (world body).
        robot_obstacles: the whole robot against each obstacle.
        left_finger_all, right_finger_all: each finger against anything.
        finger_finger: left finger against right finger.
        object_table: the object against the table.
        object_left_finger, object_right_finger: the object against each finger.
        object_robot: the object against any robot link.
        bumper: the base's bumper ring (``base_disc``) against anything: what
            the HSR's base bumpers sense.
        robot_furniture: the whole robot against each piece of furniture (and
            the walls), in the scene's order.
        base_environment: the base's own geoms (``base_link``) against
            anything: the referee's navigation collisions.
    """

    robot_table: str = "robot_table_contact"
    robot_floor: str = "robot_floor_contact"
    robot_obstacles: tuple[str, ...] = ()
    left_finger_all: str = "hand_l_contact"
    right_finger_all: str = "hand_r_contact"
    finger_finger: str = "hand_l_hand_r_contact"
    object_table: str = "object_table_contact"
    object_left_finger: str = "object_hand_l_contact"
    object_right_finger: str = "object_hand_r_contact"
    object_robot: str = "object_robot_contact"
    bumper: str = "base_bumper_contact"
    robot_furniture: tuple[str, ...] = ()
    base_environment: str = "base_environment_contact"


@dataclass(frozen=True, slots=True, kw_only=True)
class RoomObject:
    """One more object of a room scene, as built into the model.

    Attributes:
        body: its body's name (its free joint is ``<body>_joint``).
        spec: its object file.
        entry: where the room file puts it.
        bottom_m: its lowest point in its own frame [m] (<= 0).
        radius_m: the radius of its footprint about its origin [m].
    """

    body: str
    spec: ObjectSpec
    entry: RoomObjectSpec
    bottom_m: float
    radius_m: float


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class Scene:
    """A compiled scene and what was built into it.

    Attributes:
        model: the compiled MuJoCo model (build once, reset per trial).
        scene: the scene spec.
        obj: the object spec.
        robot: the robot spec.
        object_body: name of the object's body (its free joint is
            ``<object_body>_joint``).
        table_body: name of the table's static body.
        overview_camera: name of the overview camera.
        table_top_z_m: height of the table top [m].
        T_world_table: pose of the table frame (top centre), shape (4, 4).
        object_bottom_m: the object's lowest point in its own frame [m] (<= 0).
        sensors: the contact sensors' names.
        room_objects: a room's other objects.
        object_radius_m: the radius of the object's footprint [m].
    """

    model: mujoco.MjModel
    scene: SceneSpec
    obj: ObjectSpec
    robot: RobotSpec
    object_body: str
    table_body: str
    overview_camera: str
    table_top_z_m: float
    T_world_table: NDArray[np.float64]
    object_bottom_m: float
    sensors: SensorNames
    room_objects: tuple[RoomObject, ...] = ()
    object_radius_m: float = 0.0


def build_scene(scene: SceneSpec, obj: ObjectSpec, robot: RobotSpec) -> Scene:
    """Compose and compile a scene.

    Args:
        scene: the room and table.
        obj: the object placed on the table.
        robot: the robot's driver parameters.

    Returns:
        The compiled scene.

    Raises:
        WorldConfigError: the specs cannot be combined (an unknown configuration,
            an obstacle name clash, a model MuJoCo rejects).
    """
    spec, sensors = compose_spec(scene, obj, robot)
    return compile_scene(
        spec,
        sensors,
        scene=scene,
        obj=obj,
        robot=robot,
        what=f"scene {scene.name!r} with object {obj.name!r}",
    )


def scene_mjcf(
    scene: SceneSpec,
    obj: ObjectSpec,
    robot: RobotSpec,
    *,
    qpos: NDArray[np.float64] | None = None,
) -> str:
    """The composed scene as MJCF text that plain MuJoCo loads (``lucy view --mjcf``).

    Args:
        scene: the room and table.
        obj: the object.
        robot: the robot's driver parameters.
        qpos: a state to store as the keyframe ``trial_start`` (e.g. after a reset:
            the object placed, the robot at its start), or ``None``.

    Returns:
        The XML; ``mujoco.MjModel.from_xml_string`` builds the same model.

    Raises:
        WorldConfigError: MuJoCo rejects the model.
    """
    spec, _ = compose_spec(scene, obj, robot)
    if qpos is not None:
        spec.add_key(name="trial_start", qpos=[float(v) for v in qpos])
    try:
        spec.compile()
        return str(spec.to_xml())
    except ValueError as exc:
        raise WorldConfigError(
            f"MuJoCo rejected scene {scene.name!r} with object {obj.name!r}: {exc}"
        ) from exc


def compile_scene(
    spec: mujoco.MjSpec,
    sensors: SensorNames,
    *,
    scene: SceneSpec,
    obj: ObjectSpec,
    robot: RobotSpec,
    what: str,
) -> Scene:
    """Compile a composed spec (possibly extended with more bodies) into a Scene.

    Args:
        spec: from :func:`compose_spec`, with any additions.
        sensors: the sensor names :func:`compose_spec` returned.
        scene: the room and table.
        obj: the object.
        robot: the robot's driver parameters.
        what: names the model in the error message.

    Returns:
        The compiled scene.

    Raises:
        WorldConfigError: MuJoCo rejects the model.
    """
    try:
        model = spec.compile()
    except ValueError as exc:
        raise WorldConfigError(
            f"MuJoCo rejected {what}: {exc}",
            fix="Check the sizes and names in the scene and object files",
        ) from exc
    return Scene(
        model=model,
        scene=scene,
        obj=obj,
        robot=robot,
        object_body=obj.name,
        table_body="table",
        overview_camera="overview",
        table_top_z_m=scene.table.top_height_m,
        T_world_table=table_pose(scene),
        object_bottom_m=lowest_point_m(expand_shape(obj.shape)),
        sensors=sensors,
        room_objects=room_objects(scene, obj),
        object_radius_m=footprint_radius_m(obj),
    )


def footprint_radius_m(obj: ObjectSpec) -> float:
    """Radius about the object's origin that bounds its footprint in any pose [m].

    A part upright in the object frame (no tilt in its quaternion) counts with
    its horizontal extent, a tilted one with its bounding sphere: a little more
    than the footprint, never less.
    """
    radius = 0.0
    for part in expand_shape(obj.shape):
        _, x, y, _ = part.quat
        upright = abs(x) < 1e-9 and abs(y) < 1e-9
        if part.type == "sphere":
            extent = part.size[0]
        elif part.type == "box":
            extent = math.hypot(*part.size[:2]) if upright else math.hypot(*part.size)
        else:
            extent = part.size[0] if upright else math.hypot(*part.size[:2])
        radius = max(radius, math.hypot(part.pos[0], part.pos[1]) + extent)
    return radius


def room_objects(scene: SceneSpec, obj: ObjectSpec) -> tuple[RoomObject, ...]:
    """A room's other objects with their body names.

    An entry naming the trial's object is left out: the trial's object stands
    on the table as ``placement`` says. A second copy of an object gets the
    body ``<id>_2`` (then ``_3``...).
    """
    from world.scene.objects import load_object_spec

    taken = {obj.name}
    out = []
    for entry in scene.objects:
        if entry.object == obj.name:
            continue
        body, k = entry.object, 1
        while body in taken:
            k += 1
            body = f"{entry.object}_{k}"
        taken.add(body)
        spec = load_object_spec(entry.object)
        out.append(
            RoomObject(
                body=body,
                spec=spec,
                entry=entry,
                bottom_m=lowest_point_m(expand_shape(spec.shape)),
                radius_m=footprint_radius_m(spec),
            )
        )
    return tuple(out)


def table_pose(scene: SceneSpec) -> NDArray[np.float64]:
    """Pose of the table frame (centre of the top surface) in the world, (4, 4)."""
    yaw = math.radians(scene.table.yaw_deg)
    T = np.eye(4)
    T[:3, :3] = _rot_z(yaw)
    T[:3, 3] = (*scene.table.center_xy_m, scene.table.top_height_m)
    return T


def compose_spec(
    scene: SceneSpec, obj: ObjectSpec, robot: RobotSpec
) -> tuple[mujoco.MjSpec, SensorNames]:
    """Build the uncompiled model (for inspection; :func:`build_scene` compiles it).

    Returns:
        The spec and the names of the contact sensors it adds.
    """
    for config in (scene.robot_start.configuration, scene.pregrasp_configuration):
        robot.configuration(config)  # raises UnknownNameError with the choices
    _check_region(scene)
    spec = mujoco.MjSpec.from_file(str(HSRB_MJCF))
    spec.modelname = f"{scene.name}__{obj.name}"
    _apply_physics(spec, scene)
    _apply_robot(spec, robot)
    _add_room(spec, scene)
    _add_table(spec, scene)
    obstacle_sensors = _add_obstacles(spec, scene)
    furniture = _add_furniture(spec, scene)
    add_object(spec, scene, obj)
    # A room's other objects wait on the floor far behind the robot, apart.
    for index, extra in enumerate(room_objects(scene, obj), start=1):
        park = [-40.0, 0.5 * index, -extra.bottom_m + 0.001]
        add_object(spec, scene, extra.spec, body=extra.body, pos=park)
    _add_overview_camera(spec, scene)
    sensors = SensorNames(
        robot_obstacles=obstacle_sensors,
        robot_furniture=tuple(f"robot_{b}_contact" for b in furniture),
    )
    _add_contact_sensors(spec, obj.name, sensors, scene, furniture)
    return spec, sensors


def _check_region(scene: SceneSpec) -> None:
    depth, width = scene.table.top_size_m
    region = scene.placement
    x_ok = 0.0 <= region.x_from_near_edge_m[0] <= region.x_from_near_edge_m[1] <= depth
    y_ok = -0.5 * width <= region.y_m[0] <= region.y_m[1] <= 0.5 * width
    if not (x_ok and y_ok):
        raise WorldConfigError(
            f"scene {scene.name!r}: placement region x_from_near_edge_m "
            f"{region.x_from_near_edge_m}, y_m {region.y_m} is not on the "
            f"{depth} x {width} m table top",
            fix="Keep x_from_near_edge_m within [0, depth] and y_m within "
            "[-width/2, width/2], each as (low, high)",
        )


def _apply_physics(spec: mujoco.MjSpec, scene: SceneSpec) -> None:
    p = scene.physics
    opt = spec.option
    opt.timestep = p.timestep_s
    opt.integrator = _INTEGRATORS[p.integrator]
    opt.cone = _CONES[p.cone]
    opt.impratio = p.impratio
    opt.solver = _SOLVERS[p.solver]
    opt.iterations = p.iterations
    opt.ls_iterations = p.ls_iterations
    opt.tolerance = p.tolerance
    opt.noslip_iterations = p.noslip_iterations
    if p.sleep:
        opt.enableflags |= mujoco.mjtEnableBit.mjENBL_SLEEP
    # Every robot solref time constant must respect the 2-step stability floor.
    floor = OBJECT_SOLREF_TIMESTEPS * p.timestep_s
    for eq in spec.equalities:
        eq.solref = [max(eq.solref[0], floor), eq.solref[1]]
    for geom in spec.geoms:
        geom.solref = [max(geom.solref[0], floor), geom.solref[1]]


def _apply_robot(spec: mujoco.MjSpec, robot: RobotSpec) -> None:
    """Write the robot file's servo gains, limits and camera into the model."""
    for joint in (*BASE_JOINTS, *ARM_JOINTS, *HEAD_JOINTS):
        servo = robot.servos[joint]
        act = spec.actuator(joint)
        act.gainprm[0] = servo.kp
        act.biasprm[1] = -servo.kp
        act.biasprm[2] = -servo.kv
        if joint in ARM_JOINTS:  # limited at the joint so gravity compensation counts
            spec.joint(joint).actfrcrange = [-servo.max_effort, servo.max_effort]
        else:
            act.forcerange = [-servo.max_effort, servo.max_effort]
    g = robot.gripper
    hand = spec.actuator(GRIPPER_JOINT)
    hand.gainprm[0] = g.kp_Nm_per_rad
    hand.biasprm[1] = -g.kp_Nm_per_rad
    hand.biasprm[2] = -g.kv_Nms_per_rad
    hand.forcerange = [-g.max_torque_Nm, g.max_torque_Nm]
    cam = robot.camera
    spec.camera(CAMERA_NAME).fovy = math.degrees(
        2.0 * math.atan(0.5 * cam.height_px / cam.focal_px)
    )
    spec.camera(CAMERA_NAME).resolution = [cam.width_px, cam.height_px]
    spec.visual.global_.offwidth = max(cam.width_px, 640)
    spec.visual.global_.offheight = max(cam.height_px, 480)


def _add_room(spec: mujoco.MjSpec, scene: SceneSpec) -> None:
    spec.add_texture(
        name="sky",
        type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
        rgb1=[0.75, 0.8, 0.85],
        rgb2=[0.3, 0.35, 0.4],
        width=256,
        height=256,
    )
    spec.add_texture(
        name="floor_checker",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
        rgb1=[0.62, 0.6, 0.57],
        rgb2=[0.52, 0.5, 0.47],
        width=256,
        height=256,
    )
    floor_mat = spec.add_material(name="floor", texrepeat=[8, 8], reflectance=0.0)
    floor_mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "floor_checker"
    spec.worldbody.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[*scene.floor_size_m, 0.05],
        material="floor",
        contype=_ENV_CONTYPE,
        conaffinity=_ENV_CONAFFINITY,
    )
    for i, light in enumerate(scene.lights):
        spec.worldbody.add_light(
            name=f"light_{i}",
            pos=list(light.pos_m),
            dir=list(light.dir),
            type=(
                mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
                if light.directional
                else mujoco.mjtLightType.mjLIGHT_SPOT
            ),
            diffuse=list(light.diffuse),
            castshadow=int(light.castshadow),
        )
    spec.visual.quality.offsamples = scene.rendering.msaa_samples
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]
    spec.visual.headlight.diffuse = [0.35, 0.35, 0.35]
    # Depth is rendered between znear and zfar (both times the model extent).
    spec.stat.extent = 2.0
    spec.visual.map.znear = 0.02  # 0.04 m
    spec.visual.map.zfar = 10.0  # 20 m


def _add_table(spec: mujoco.MjSpec, scene: SceneSpec) -> None:
    t = scene.table
    yaw = math.radians(t.yaw_deg)
    body = spec.worldbody.add_body(
        name="table", pos=[*t.center_xy_m, 0.0], quat=_quat_z(yaw)
    )
    common = {
        "type": mujoco.mjtGeom.mjGEOM_BOX,
        "rgba": list(t.rgba),
        "friction": [t.friction, 0.005, 0.0001],
        "contype": _ENV_CONTYPE,
        "conaffinity": _ENV_CONAFFINITY,
    }
    half_top = 0.5 * t.top_thickness_m
    body.add_geom(
        name="table_top",
        size=[0.5 * t.top_size_m[0], 0.5 * t.top_size_m[1], half_top],
        pos=[0.0, 0.0, t.top_height_m - half_top],
        **common,
    )
    leg_h = 0.5 * (t.top_height_m - t.top_thickness_m)
    lx = 0.5 * t.top_size_m[0] - t.leg_width_m
    ly = 0.5 * t.top_size_m[1] - t.leg_width_m
    for i, (sx, sy) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1))):
        body.add_geom(
            name=f"table_leg_{i}",
            size=[0.5 * t.leg_width_m, 0.5 * t.leg_width_m, leg_h],
            pos=[sx * lx, sy * ly, leg_h],
            **common,
        )


def _add_obstacles(spec: mujoco.MjSpec, scene: SceneSpec) -> tuple[str, ...]:
    T = table_pose(scene)
    names = []
    for obstacle in scene.obstacles:
        centre = T @ np.array([*obstacle.center_xy_m, 0.5 * obstacle.size_m[2], 1.0])
        yaw = math.radians(scene.table.yaw_deg + obstacle.yaw_deg)
        body = spec.worldbody.add_body(
            name=f"obstacle_{obstacle.name}", pos=centre[:3].tolist(), quat=_quat_z(yaw)
        )
        body.add_geom(
            name=f"obstacle_{obstacle.name}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.5 * s for s in obstacle.size_m],
            rgba=list(obstacle.rgba),
            contype=_ENV_CONTYPE,
            conaffinity=_ENV_CONAFFINITY,
        )
        names.append(f"robot_obstacle_{obstacle.name}_contact")
    return tuple(names)


def _add_furniture(spec: mujoco.MjSpec, scene: SceneSpec) -> tuple[str, ...]:
    """A room's furniture and walls as static bodies; returns their body names."""
    bodies = []
    common = {
        "type": mujoco.mjtGeom.mjGEOM_BOX,
        "contype": _ENV_CONTYPE,
        "conaffinity": _ENV_CONAFFINITY,
    }
    for f in scene.furniture:
        name = f"furniture_{f.name}"
        body = spec.worldbody.add_body(
            name=name,
            pos=[*f.center_xy_m, 0.0],
            quat=_quat_z(math.radians(f.yaw_deg)),
        )
        look = {
            "rgba": list(f.rgba),
            "friction": [f.friction, 0.005, 0.0001],
            **common,
        }
        depth, width, height = f.size_m
        if f.kind == "block":
            body.add_geom(
                name=f"{name}_block",
                size=[0.5 * depth, 0.5 * width, 0.5 * height],
                pos=[0.0, 0.0, 0.5 * height],
                **look,
            )
        else:
            half_top = 0.5 * f.top_thickness_m
            body.add_geom(
                name=f"{name}_top",
                size=[0.5 * depth, 0.5 * width, half_top],
                pos=[0.0, 0.0, height - half_top],
                **look,
            )
            leg_h = 0.5 * (height - f.top_thickness_m)
            lx, ly = 0.5 * depth - f.leg_width_m, 0.5 * width - f.leg_width_m
            for i, (sx, sy) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1))):
                body.add_geom(
                    name=f"{name}_leg_{i}",
                    size=[0.5 * f.leg_width_m, 0.5 * f.leg_width_m, leg_h],
                    pos=[sx * lx, sy * ly, leg_h],
                    **look,
                )
        bodies.append(name)
    walls = scene.walls
    if walls is not None:
        body = spec.worldbody.add_body(name="walls", pos=[*walls.center_xy_m, 0.0])
        hx, hy = 0.5 * walls.size_m[0], 0.5 * walls.size_m[1]
        t, h = walls.thickness_m, walls.height_m
        for i, (pos, size) in enumerate(
            (
                ([hx + 0.5 * t, 0.0], [0.5 * t, hy + t]),
                ([-hx - 0.5 * t, 0.0], [0.5 * t, hy + t]),
                ([0.0, hy + 0.5 * t], [hx + t, 0.5 * t]),
                ([0.0, -hy - 0.5 * t], [hx + t, 0.5 * t]),
            )
        ):
            body.add_geom(
                name=f"wall_{i}",
                size=[*size, 0.5 * h],
                pos=[*pos, 0.5 * h],
                rgba=list(walls.rgba),
                **common,
            )
        bodies.append("walls")
    return tuple(bodies)


def add_object(
    spec: mujoco.MjSpec,
    scene: SceneSpec,
    obj: ObjectSpec,
    *,
    body: str | None = None,
    pos: list[float] | None = None,
) -> None:
    """Add an object as a free body, with the contact settings of its file.

    Args:
        spec: the model being composed.
        scene: gives the table and the timestep.
        obj: the object.
        body: its body's name (default: the object id).
        pos: where it waits until a reset places it [m] (default: above the
            table's centre).
    """
    name = body or obj.name
    parts = expand_shape(obj.shape)
    volumes = [primitive_volume_m3(p) for p in parts]
    total = sum(volumes)
    if pos is None:
        pos = [
            *scene.table.center_xy_m,
            scene.table.top_height_m - lowest_point_m(parts) + 0.05,
        ]
    body_spec = spec.worldbody.add_body(name=name, pos=pos)
    body_spec.add_freejoint(name=f"{name}_joint")
    timestep = scene.physics.timestep_s
    if obj.softness is None:
        solref = (OBJECT_SOLREF_TIMESTEPS * timestep, 1.0)
        solimp = OBJECT_SOLIMP
    else:
        solref = soft_contact_solref(obj.softness, obj.mass_kg, timestep)
        solimp = SOFT_OBJECT_SOLIMP
    for i, (part, volume) in enumerate(zip(parts, volumes, strict=True)):
        _add_part(body_spec, f"{name}_geom_{i}", part, obj.mass_kg * volume / total)
        geom = spec.geom(f"{name}_geom_{i}")
        geom.rgba = list(obj.rgba)
        geom.friction = list(obj.friction)
        geom.condim = obj.condim
        geom.priority = _OBJECT_PRIORITY
        geom.solref = list(solref)
        geom.solimp = list(solimp)
        geom.contype = _ENV_CONTYPE
        geom.conaffinity = _ENV_CONAFFINITY


def soft_contact_solref(
    softness: SoftnessSpec, mass_kg: float, timestep_s: float
) -> tuple[float, float]:
    r"""MuJoCo's direct solref ``(-k, -b)`` that gives a contact point a stiffness.

    With a constant impedance d (:data:`SOFT_IMPEDANCE`) and a solref of
    ``(-k, -b)``, MuJoCo's soft contact at rest carries a normal force
    ``f = k r / ((1 - d) A)`` at a depth r (MuJoCo docs, "Solver parameters":
    reference acceleration ``-(b v + k r) / d``, regulariser ``R = (1 - d) / d A``,
    and ``f = -a_ref / R`` at rest), where A is the contact's inverse mass: 1 / mass
    for the object on a static geom. So

    .. math:: k = K (1 - d) / m, \qquad b = 2 \zeta \sqrt{k},

    and the depth moves as a mass-spring with natural frequency sqrt(k) and
    damping ratio zeta. Against a moving body (a finger) A grows by that body's
    inverse mass and the contact is a little softer (docs/world.md).

    Args:
        softness: stiffness K [N/m] and damping ratio zeta [-].
        mass_kg: the object's mass m [kg].
        timestep_s: the physics timestep [s].

    Returns:
        ``(-k, -b)`` for ``geom.solref``: k [1/s^2], b [1/s].

    Raises:
        WorldConfigError: the contact would be faster than MuJoCo integrates
            stably: its time constant ``2 / b`` below ``OBJECT_SOLREF_TIMESTEPS``
            timesteps (MuJoCo's own limit for solref time constants).
    """
    k = softness.stiffness_N_per_m * (1.0 - SOFT_IMPEDANCE) / mass_kg
    b = 2.0 * softness.damping_ratio * math.sqrt(k)
    min_timeconst_s = OBJECT_SOLREF_TIMESTEPS * timestep_s
    if 2.0 / b < min_timeconst_s:
        # b <= 2 / tc_min  <=>  K <= m / ((1 - d) (zeta tc_min)^2)
        max_stiffness = mass_kg / (
            (1.0 - SOFT_IMPEDANCE) * (softness.damping_ratio * min_timeconst_s) ** 2
        )
        raise WorldConfigError(
            f"softness.stiffness_N_per_m {softness.stiffness_N_per_m:g} with "
            f"damping_ratio {softness.damping_ratio:g} on a {mass_kg:g} kg object "
            f"gives a contact time constant of {2.0 / b:.4f} s, below "
            f"{min_timeconst_s:g} s ({OBJECT_SOLREF_TIMESTEPS:g} timesteps)",
            fix=f"Use stiffness_N_per_m <= {math.floor(max_stiffness)}, a lower "
            "damping_ratio, or leave softness out for a rigid object",
        )
    return (-k, -b)


def _add_part(body: mujoco.MjsBody, name: str, part: Primitive, mass: float) -> None:
    size = list(part.size) + [0.0] * (3 - len(part.size))
    body.add_geom(
        name=name,
        type=_GEOM[part.type],
        size=size,
        pos=list(part.pos),
        quat=list(part.quat),
        mass=mass,
    )


def _add_overview_camera(spec: mujoco.MjSpec, scene: SceneSpec) -> None:
    cam = scene.overview_camera
    pos = np.asarray(cam.pos_m, dtype=float)
    back = pos - np.asarray(cam.target_m, dtype=float)  # camera +z points backwards
    if np.linalg.norm(back[:2]) < 1e-9:
        raise WorldConfigError(
            f"overview camera of scene {scene.name!r} looks straight down",
            fix="Move overview_camera.pos_m sideways from target_m",
        )
    z = back / np.linalg.norm(back)
    x = np.cross([0.0, 0.0, 1.0], z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.column_stack([x, y, z]).flatten())
    spec.worldbody.add_camera(
        name="overview", pos=pos.tolist(), quat=quat.tolist(), fovy=cam.fovy_deg
    )


_FOUND_AND_FORCE = (1 << int(mujoco.mjtConDataField.mjCONDATA_FOUND)) | (
    1 << int(mujoco.mjtConDataField.mjCONDATA_FORCE)
)
_NETFORCE = 3  # mjtConReduce: 0 none, 1 mindist, 2 maxforce, 3 netforce


def _add_contact_sensors(
    spec: mujoco.MjSpec,
    object_body: str,
    names: SensorNames,
    scene: SceneSpec,
    furniture: tuple[str, ...] = (),
) -> None:
    xbody, body = mujoco.mjtObj.mjOBJ_XBODY, mujoco.mjtObj.mjOBJ_BODY
    pairs: list[tuple[str, mujoco.mjtObj, str, mujoco.mjtObj | None, str]] = [
        (names.robot_table, xbody, ROBOT_ROOT, body, "table"),
        (names.robot_floor, xbody, ROBOT_ROOT, body, "world"),
        (names.left_finger_all, xbody, LEFT_FINGER_ROOT, None, ""),
        (names.right_finger_all, xbody, RIGHT_FINGER_ROOT, None, ""),
        (names.finger_finger, xbody, LEFT_FINGER_ROOT, xbody, RIGHT_FINGER_ROOT),
        (names.object_table, body, object_body, body, "table"),
        (names.object_left_finger, body, object_body, xbody, LEFT_FINGER_ROOT),
        (names.object_right_finger, body, object_body, xbody, RIGHT_FINGER_ROOT),
        (names.object_robot, body, object_body, xbody, ROBOT_ROOT),
    ]
    pairs.append((names.bumper, mujoco.mjtObj.mjOBJ_GEOM, BUMPER_GEOM, None, ""))
    for sensor, obstacle in zip(names.robot_obstacles, scene.obstacles, strict=True):
        pairs.append((sensor, xbody, ROBOT_ROOT, body, f"obstacle_{obstacle.name}"))
    for sensor, furniture_body in zip(names.robot_furniture, furniture, strict=True):
        pairs.append((sensor, xbody, ROBOT_ROOT, body, furniture_body))
    pairs.append((names.base_environment, body, BASE_BODY, None, ""))
    for name, objtype, objname, reftype, refname in pairs:
        s = spec.add_sensor(
            name=name,
            type=mujoco.mjtSensor.mjSENS_CONTACT,
            objtype=objtype,
            objname=objname,
        )
        if reftype is not None:
            s.reftype = reftype
            s.refname = refname
        s.intprm[0] = _FOUND_AND_FORCE
        s.intprm[1] = _NETFORCE
        s.intprm[2] = 1


def _rot_z(yaw: float) -> NDArray[np.float64]:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _quat_z(yaw: float) -> list[float]:
    return [math.cos(0.5 * yaw), 0.0, 0.0, math.sin(0.5 * yaw)]
