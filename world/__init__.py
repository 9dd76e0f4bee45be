"""The simulated Toyota HSR and its rooms (MuJoCo, Pinocchio, OpenCV).

Rendering defaults to the headless EGL backend (``MUJOCO_GL=egl``); set
``MUJOCO_GL`` before importing to choose another one.

Typical use::

    from world import HSR, Sim
    from world.referee import Referee

    sim = Sim.load("dining_table", "mug")  # build once
    hsr = HSR(sim)  # robot-side interface (registers its drivers)
    referee = Referee(sim)  # ground truth, for judging only
    sim.reset(seed=3)  # per trial: place the object, settle, clock to 0
    hsr.command_base_velocity(0.1, 0.0, 0.0)
    sim.advance(1.0)
"""

import os

# MuJoCo picks its GL backend when it is first imported; default to headless EGL
# so rendering works on machines without a display. A user's own choice wins.
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"])

from world.errors import (
    ControllerPeriodError,
    PlacementError,
    UnknownNameError,
    WorldConfigError,
    WorldError,
)
from world.robot.hsr import HSR
from world.robot.kinematics import HSRKinematics
from world.robot.laser import LaserScan, LaserSpec
from world.robot.names import (
    ARM_JOINTS,
    BASE_JOINTS,
    CAMERA_NAME,
    GRASP_SITE,
    GRIPPER_JOINT,
    HEAD_JOINTS,
    HSRB_MJCF,
    PALM_BODY,
)
from world.robot.readings import (
    BasePose,
    FingerContactForces,
    JointState,
    RGBDFrame,
    Wrench,
)
from world.robot.spec import RobotSpec, available_robots, load_robot_spec
from world.scene.compose import Scene, build_scene
from world.scene.objects import ObjectSpec, available_objects, load_object_spec
from world.scene.placement import ObjectPlacement
from world.scene.spec import SceneSpec, available_scenes, load_scene_spec
from world.sim import Controller, ResetInfo, Sim
from world.wholebody.motion import MotionSource

__all__ = (
    "ARM_JOINTS",
    "BASE_JOINTS",
    "CAMERA_NAME",
    "GRASP_SITE",
    "GRIPPER_JOINT",
    "HEAD_JOINTS",
    "HSR",
    "HSRB_MJCF",
    "PALM_BODY",
    "BasePose",
    "Controller",
    "ControllerPeriodError",
    "FingerContactForces",
    "HSRKinematics",
    "JointState",
    "LaserScan",
    "LaserSpec",
    "MotionSource",
    "ObjectPlacement",
    "ObjectSpec",
    "PlacementError",
    "RGBDFrame",
    "ResetInfo",
    "RobotSpec",
    "Scene",
    "SceneSpec",
    "Sim",
    "UnknownNameError",
    "WorldConfigError",
    "WorldError",
    "Wrench",
    "available_objects",
    "available_robots",
    "available_scenes",
    "build_scene",
    "load_object_spec",
    "load_robot_spec",
    "load_scene_spec",
)
