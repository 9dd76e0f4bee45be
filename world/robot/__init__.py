"""The robot-side interface of the simulated HSR: what its drivers give a program.

``names`` (joints, frames, sensors of hsrb.xml), ``spec`` (the robot file), ``hsr``
(:class:`HSR`: sensing and commands), ``depth_model`` (what the head camera's
depth sensor reports for the rendered depth), ``drivers`` (servo set points at the
driver rate), ``readings`` (frozen sensor values), ``laser`` (the base laser range
finder: :class:`LaserScan`, :class:`LaserSpec`, :class:`BaseLaser`),
``kinematics`` (the Pinocchio model), ``travel`` (:class:`BaseTravel`: distance
the base drove, from odometry).
"""

from world.robot.depth_model import (
    DepthModelParams,
    apply_depth_model,
    axial_sigma_m,
)
from world.robot.drivers import (
    COMMANDABLE_JOINTS,
    BaseDriver,
    FollowingErrorLimit,
    GripperDriver,
    HSRDrivers,
    JointDriver,
)
from world.robot.hsr import (
    HSR,
)
from world.robot.kinematics import (
    HSRKinematics,
)
from world.robot.laser import (
    LASER_SITE,
    BaseLaser,
    LaserScan,
    LaserSpec,
)
from world.robot.names import (
    ARM_JOINTS,
    BASE_JOINTS,
    CAMERA_BODY,
    CAMERA_NAME,
    DISTAL_PAD_OFFSET_RAD,
    FINGER_JOINTS,
    FT_FORCE_SENSOR,
    FT_SITE,
    FT_TORQUE_SENSOR,
    GRASP_SITE,
    GRIPPER_JOINT,
    HEAD_JOINTS,
    HSRB_MJCF,
    LEFT_FINGER_ROOT,
    PALM_BODY,
    RIGHT_FINGER_ROOT,
    ROBOT_ROOT,
    SERVO_JOINTS,
    TORSO_JOINT,
    TORSO_LIFT_RATIO,
)
from world.robot.readings import (
    BasePose,
    FingerContactForces,
    JointState,
    RGBDFrame,
    Wrench,
)
from world.robot.spec import (
    BaseLimitsSpec,
    CameraSpec,
    GripperSpec,
    RobotSpec,
    ServoSpec,
    available_robots,
    load_robot_spec,
)
from world.robot.travel import (
    BaseTravel,
)

__all__ = (
    "ARM_JOINTS",
    "BASE_JOINTS",
    "CAMERA_BODY",
    "CAMERA_NAME",
    "COMMANDABLE_JOINTS",
    "DISTAL_PAD_OFFSET_RAD",
    "FINGER_JOINTS",
    "FT_FORCE_SENSOR",
    "FT_SITE",
    "FT_TORQUE_SENSOR",
    "GRASP_SITE",
    "GRIPPER_JOINT",
    "HEAD_JOINTS",
    "HSR",
    "HSRB_MJCF",
    "LASER_SITE",
    "LEFT_FINGER_ROOT",
    "PALM_BODY",
    "RIGHT_FINGER_ROOT",
    "ROBOT_ROOT",
    "SERVO_JOINTS",
    "TORSO_JOINT",
    "TORSO_LIFT_RATIO",
    "BaseDriver",
    "BaseLaser",
    "BaseLimitsSpec",
    "BasePose",
    "BaseTravel",
    "CameraSpec",
    "DepthModelParams",
    "FingerContactForces",
    "FollowingErrorLimit",
    "GripperDriver",
    "GripperSpec",
    "HSRDrivers",
    "HSRKinematics",
    "JointDriver",
    "JointState",
    "LaserScan",
    "LaserSpec",
    "RGBDFrame",
    "RobotSpec",
    "ServoSpec",
    "Wrench",
    "apply_depth_model",
    "available_robots",
    "axial_sigma_m",
    "load_robot_spec",
)
