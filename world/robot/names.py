"""Names of the HSR's joints, frames and sensors in ``world/assets/hsrb/hsrb.xml``.

Code refers to joints and frames by these names, never by index. They are the link
and joint names of the HSR-B URDF (``shared/hsr/hsrb_kinematics.yaml``) plus the few
that the simulation adds (``grasp_point``, the sensor names).
"""

from __future__ import annotations

from pathlib import Path

__all__ = (
    "ARM_JOINTS",
    "BASE_JOINTS",
    "BUMPER_GEOM",
    "CAMERA_BODY",
    "CAMERA_NAME",
    "DISTAL_PAD_OFFSET_RAD",
    "FINGER_JOINTS",
    "FT_FORCE_SENSOR",
    "FT_SITE",
    "FT_TORQUE_SENSOR",
    "GRASP_SITE",
    "GRIPPER_JOINT",
    "HEAD_JOINTS",
    "HSRB_MJCF",
    "LEFT_FINGER_ROOT",
    "PALM_BODY",
    "RIGHT_FINGER_ROOT",
    "ROBOT_ROOT",
    "SERVO_JOINTS",
    "TORSO_JOINT",
    "TORSO_LIFT_RATIO",
)

#: The robot alone, loadable by MuJoCo and by ``pinocchio.buildModelFromMJCF``.
HSRB_MJCF: Path = Path(__file__).resolve().parents[1] / "assets" / "hsrb" / "hsrb.xml"

#: Holonomic base in the world (odometry frame): x [m], y [m], yaw [rad].
BASE_JOINTS: tuple[str, str, str] = ("odom_x", "odom_y", "odom_t")
#: The five arm joints, base to hand (MoveIt group "arm").
ARM_JOINTS: tuple[str, ...] = (
    "arm_lift_joint",
    "arm_flex_joint",
    "arm_roll_joint",
    "wrist_flex_joint",
    "wrist_roll_joint",
)
#: Head pan and tilt (negative tilt looks down).
HEAD_JOINTS: tuple[str, str] = ("head_pan_joint", "head_tilt_joint")
#: The single actuated gripper joint (+1.24 rad fully open).
GRIPPER_JOINT = "hand_motor_joint"
#: Finger joints that follow ``hand_motor_joint`` through equality constraints.
FINGER_JOINTS: tuple[str, ...] = (
    "hand_l_proximal_joint",
    "hand_l_distal_joint",
    "hand_r_proximal_joint",
    "hand_r_distal_joint",
)
#: Each distal joint = -(its proximal joint) + this, so the pads keep a constant
#: -5 deg angle to the palm (the URDF mimic offset).
DISTAL_PAD_OFFSET_RAD = -0.087
#: The torso follows the arm lift: ``torso = TORSO_LIFT_RATIO * arm_lift``.
TORSO_JOINT = "torso_lift_joint"
TORSO_LIFT_RATIO = 0.5
#: Joints with a velocity servo (base, arm, head), in actuator order.
SERVO_JOINTS: tuple[str, ...] = (*BASE_JOINTS, *ARM_JOINTS, *HEAD_JOINTS)

#: Root body of the robot: its subtree is the whole robot.
ROBOT_ROOT = "base_link"
#: The base's disc, where the real HSR has its bumper ring (front and back).
BUMPER_GEOM = "base_disc"
#: Roots of the two finger subtrees (proximal + distal phalanx).
LEFT_FINGER_ROOT = "hand_l_proximal_link"
RIGHT_FINGER_ROOT = "hand_r_proximal_link"
#: End-effector link of the official software (MoveIt "eef" parent link).
PALM_BODY = "hand_palm_link"
#: Grasp point site, 0.065 m out of the palm along its +z (approach) axis.
GRASP_SITE = "grasp_point"
#: Head RGB-D camera: the MuJoCo camera and its optical-frame body.
CAMERA_NAME = "head_rgbd_sensor"
CAMERA_BODY = "head_rgbd_sensor_link"
#: Wrist force-torque sensor site and its two MuJoCo sensors.
FT_SITE = "wrist_ft_sensor_frame"
FT_FORCE_SENSOR = "wrist_ft_force"
FT_TORQUE_SENSOR = "wrist_ft_torque"
