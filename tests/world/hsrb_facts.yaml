# Facts the world tests check hsrb.xml against, copied from shared/hsr/hsrb_kinematics.yaml
# (sources: shared/hsr/SOURCES.md) so the tests run on a fresh clone.
# fk_checks: joint values not listed are 0; positions in base_link [m]; quaternions w x y z.
fk_checks:
  - q: {}
    hand_palm_link: {pos: [0.1580, 0.0780, 0.8255], quat: [0.0, 0.0, 0.0, -1.0]}
    head_rgbd_sensor_link: {pos: [-0.0598, 0.0220, 0.9672], quat: [0.5, -0.5, 0.5, -0.5]}
  - q: {wrist_flex_joint: -1.57}
    hand_palm_link: {pos: [0.2865, 0.0780, 0.6731], quat: [0.0, -0.7068, 0.0, -0.7074]}
  - q: {arm_roll_joint: -1.57, wrist_flex_joint: -1.57}
    hand_palm_link: {pos: [0.1461, -0.0625, 0.6731], quat: [0.5, 0.5, -0.4996, 0.5004]}
  - q: {arm_flex_joint: -1.57}
    hand_palm_link: {pos: [0.6265, 0.0780, 0.3234]}
  - q: {arm_lift_joint: 0.3, arm_flex_joint: -0.5, wrist_flex_joint: -1.07}
    hand_palm_link: {pos: [0.4513, 0.0780, 0.9285], quat: [0.0, -0.7068, 0.0, -0.7074]}
    head_rgbd_sensor_link: {pos: [-0.0598, 0.0220, 1.1172]}
  - q: {arm_lift_joint: 0.2, arm_flex_joint: -0.8, arm_roll_joint: 0.4, wrist_flex_joint: -0.6, wrist_roll_joint: 0.9, head_pan_joint: 0.3, head_tilt_joint: -0.5}
    hand_palm_link: {pos: [0.5244, 0.1199, 0.8008], quat: [0.5040, -0.5599, 0.2925, -0.5890]}
    head_rgbd_sensor_link: {pos: [0.0443, 0.0367, 1.0791], quat: [0.4106, -0.6922, 0.5104, -0.3028]}
  - q: {arm_lift_joint: 0.69}
    hand_palm_link: {pos: [0.1580, 0.0780, 1.5155]}
    head_rgbd_sensor_link: {pos: [-0.0598, 0.0220, 1.3122]}

# Joint position limits [m or rad] (HSRB_DESC).
joint_limits:
  torso_lift_joint: [0.0, 0.345]
  head_pan_joint: [-3.84, 1.75]
  head_tilt_joint: [-1.57, 0.52]
  arm_lift_joint: [0.0, 0.69]
  arm_flex_joint: [-2.62, 0.0]
  arm_roll_joint: [-2.09, 3.84]
  wrist_flex_joint: [-1.92, 1.22]
  wrist_roll_joint: [-1.92, 3.67]
  hand_motor_joint: [-0.798, 1.24]

# Link masses [kg] (HSRB_DESC; base_link at its real mass).
link_masses:
  base_link: 11.017971
  base_roll_link: 10.239419
  torso_lift_link: 3.420779
  head_pan_link: 0.571903
  head_tilt_link: 2.123802
  arm_lift_link: 1.275819
  arm_flex_link: 1.339295
  arm_roll_link: 0.247936
  wrist_flex_link: 0.681225
  wrist_roll_link: 0.761692
  hand_palm_link: 0.15
  hand_l_spring_proximal_link: 0.043589
  hand_l_distal_link: 0.027731
  hand_r_spring_proximal_link: 0.043956
  hand_r_distal_link: 0.020927

# Gripper opening: width = 2 * 0.070 * sin(q) + 2 * 0.002194 (CTRL), examples.
gripper_width_examples: {0.0: 0.0044, 0.5: 0.0715, 1.0: 0.1222, 1.24: 0.1368}

# Head camera (ROS2DOC): 640 x 480, fx = fy = 554.3827.
camera: {width: 640, height: 480, focal_px: 554.3827}
