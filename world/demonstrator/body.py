"""The demonstrator: a board-carrying body that moves along a demonstration path.

A person demonstrating a grasp holds a marker board and moves it the way the hand
should move. Here the board is a mocap body (moved kinematically, colliding with
nothing) added to a scene's model: a thin plate whose front face carries the board's
texture on a two-triangle mesh with explicit texture coordinates, so that the
printed markers sit exactly where :class:`world.demonstrator.board.MarkerBoard`
expects them. :class:`Demonstrator` is a Sim controller that puts the body, every
physics step, where the path says: the path is the grasp frame in the robot's base
frame (as the robot stood when the demonstration started), and the board is held at
the file's ``board_in_grasp`` offset from it.
"""

from __future__ import annotations

import mujoco
import numpy as np
from numpy.typing import NDArray

from world.demonstrator.board import MarkerBoard
from world.demonstrator.path import DemonstratorPath
from world.demonstrator.spec import DemoSpec
from world.errors import WorldConfigError
from world.robot.spec import load_robot_spec
from world.scene.compose import Scene, compile_scene, compose_spec
from world.scene.objects import load_object_spec
from world.scene.spec import load_scene_spec
from world.sim import Sim

__all__ = ("DEMONSTRATOR_BODY", "Demonstrator", "add_demonstrator", "build_demo_scene")

#: Name of the mocap body that carries the board.
DEMONSTRATOR_BODY = "demonstrator"
#: Thickness of the plate behind the printed face [m].
_PLATE_THICKNESS_M = 0.004
#: The printed face's material: matte, slightly self-lit so that a board turned away
#: from the lights still shows its markers, as paper under room light does.
_FACE_EMISSION = 0.25


def add_demonstrator(spec: mujoco.MjSpec, board: MarkerBoard) -> None:
    """Add the board-carrying mocap body to an uncompiled model.

    The body's frame is the board frame (origin at the plate's centre, z out of the
    printed face). It starts far below the floor; the :class:`Demonstrator` moves it.

    Args:
        spec: the model (e.g. from :func:`world.scene.compose.compose_spec`).
        board: the board to print on it.
    """
    face = board.texture()
    height_px, width_px = face.shape[:2]
    texture = spec.add_texture(
        name="demonstrator_board",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        width=width_px,
        height=height_px,
        nchannel=3,
    )
    texture.data = face.tobytes()
    material = spec.add_material(
        name="demonstrator_board",
        specular=0.0,
        shininess=0.0,
        reflectance=0.0,
        emission=_FACE_EMISSION,
    )
    material.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "demonstrator_board"
    hw, hh = (0.5 * s for s in board.spec.plate_size_m)
    mesh = spec.add_mesh(name="demonstrator_face")
    mesh.uservert = [-hw, -hh, 0.0, hw, -hh, 0.0, hw, hh, 0.0, -hw, hh, 0.0]
    mesh.userface = [0, 1, 2, 0, 2, 3]  # counter-clockwise seen from +z: faces +z
    # Texture v runs down the image: the top edge (y = +hh) is image row 0.
    mesh.usertexcoord = [0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]
    mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL
    body = spec.worldbody.add_body(
        name=DEMONSTRATOR_BODY, mocap=True, pos=[0.0, 0.0, -10.0]
    )
    no_contact = {"contype": 0, "conaffinity": 0}
    body.add_geom(
        name="demonstrator_face",
        type=mujoco.mjtGeom.mjGEOM_MESH,
        meshname="demonstrator_face",
        material="demonstrator_board",
        mass=0.0,
        **no_contact,
    )
    body.add_geom(
        name="demonstrator_plate",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[hw, hh, 0.5 * _PLATE_THICKNESS_M],
        # Just behind the face, so the face is never inside the plate.
        pos=[0.0, 0.0, -0.5 * _PLATE_THICKNESS_M - 1e-4],
        rgba=[0.25, 0.25, 0.28, 1.0],
        mass=0.05,
        **no_contact,
    )


def build_demo_scene(spec: DemoSpec, board: MarkerBoard) -> Scene:
    """The demonstration's scene with the demonstrator in it, compiled.

    Args:
        spec: the demonstration (its scene, object and robot names).
        board: the board the demonstrator holds.

    Returns:
        A scene to build a :class:`world.Sim` from.

    Raises:
        UnknownNameError: an unknown scene, object or robot name.
        WorldConfigError: MuJoCo rejects the model.
    """
    scene = load_scene_spec(spec.scene)
    obj = load_object_spec(spec.object)
    robot = load_robot_spec(spec.robot)
    mj_spec, sensors = compose_spec(scene, obj, robot)
    add_demonstrator(mj_spec, board)
    return compile_scene(
        mj_spec,
        sensors,
        scene=scene,
        obj=obj,
        robot=robot,
        what=f"the demonstration scene of {spec.name!r}",
    )


class Demonstrator:
    """Moves the demonstrator body along the path, as a Sim controller.

    Args:
        sim: a Sim whose model has the demonstrator body (:func:`add_demonstrator`).
        spec: the demonstration.
        T_world_base: the robot's base pose the path is given in, (4, 4) (where
            the robot stood when the demonstration started).
        start_time_s: sim time at which the path starts [s].
    """

    def __init__(
        self,
        sim: Sim,
        spec: DemoSpec,
        T_world_base: NDArray[np.float64],
        *,
        start_time_s: float = 0.0,
    ) -> None:
        self._sim = sim
        self._path = DemonstratorPath(spec.path)
        self._T_world_base = np.array(T_world_base, dtype=np.float64)
        self._T_grasp_board = spec.board_in_grasp.matrix
        self._start = start_time_s
        body = sim.index.body_id(DEMONSTRATOR_BODY)
        self._mocap = int(sim.model.body_mocapid[body])
        if self._mocap < 0:
            raise WorldConfigError(f"body {DEMONSTRATOR_BODY!r} is not a mocap body")

    @property
    def period_s(self) -> float:
        """One physics step [s]: the body moves every step."""
        return self._sim.timestep_s

    @property
    def path(self) -> DemonstratorPath:
        """The grasp frame's path in the base frame."""
        return self._path

    @property
    def T_grasp_board(self) -> NDArray[np.float64]:
        """Pose of the board frame in the grasp frame, (4, 4)."""
        return self._T_grasp_board.copy()

    def path_time_s(self, time_s: float) -> float:
        """Time along the path at sim time ``time_s`` [s]."""
        return time_s - self._start

    def T_base_grasp(self, time_s: float) -> NDArray[np.float64]:
        """The demonstrated grasp frame in the base frame at sim time ``time_s``."""
        return self._path.pose(self.path_time_s(time_s))

    def update(self, time_s: float) -> None:
        """Put the board where the path says at sim time ``time_s``."""
        T = self._T_world_base @ self.T_base_grasp(time_s) @ self._T_grasp_board
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, T[:3, :3].flatten())
        self._sim.data.mocap_pos[self._mocap] = T[:3, 3]
        self._sim.data.mocap_quat[self._mocap] = quat

    def T_world_board_actual(self) -> NDArray[np.float64]:
        """Where the board body is in the sim now (ground truth), (4, 4)."""
        d = self._sim.data
        body = self._sim.index.body_id(DEMONSTRATOR_BODY)
        T = np.eye(4)
        T[:3, :3] = d.xmat[body].reshape(3, 3)
        T[:3, 3] = d.xpos[body]
        return T
