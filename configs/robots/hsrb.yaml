# Toyota HSR-B: how the simulated drivers behave, and named joint configurations.
# The robot itself (links, joints, position limits, masses) is world/assets/hsrb/hsrb.xml.
# Facts: shared/hsr/hsrb_kinematics.yaml (keys in brackets). Servo gains are ours,
# chosen for a critically damped ~40 rad/s (base) to ~80 rad/s (wrist) servo on the
# link inertias; see docs/world.md.
name: hsrb
driver_period_s: 0.01            # real controller_manager rate 100 Hz [BRINGUP]

# Per servo: max_velocity [m/s | rad/s], max_acceleration (of position commands)
# [m/s^2 | rad/s^2], kp [N/m | N m/rad], kv [N s/m | N m s/rad], max_effort [N | N m].
# Arm and head speed/acceleration: the real planner's time-optimal filter [MANIP].
servos:
  odom_x: {max_velocity: 0.2, max_acceleration: 0.2, kp: 50000.0, kv: 2600.0, max_effort: 500.0}   # 0.2 m/s [MOVEIT]
  odom_y: {max_velocity: 0.2, max_acceleration: 0.2, kp: 50000.0, kv: 2600.0, max_effort: 500.0}
  odom_t: {max_velocity: 1.0, max_acceleration: 1.5, kp: 1600.0, kv: 80.0, max_effort: 100.0}     # 1.0 rad/s [MOVEIT]
  arm_lift_joint: {max_velocity: 0.15, max_acceleration: 0.15, kp: 20000.0, kv: 700.0, max_effort: 300.0}
  arm_flex_joint: {max_velocity: 1.0, max_acceleration: 1.0, kp: 1000.0, kv: 37.0, max_effort: 100.0}
  arm_roll_joint: {max_velocity: 1.0, max_acceleration: 1.0, kp: 200.0, kv: 5.0, max_effort: 100.0}
  wrist_flex_joint: {max_velocity: 1.0, max_acceleration: 1.0, kp: 200.0, kv: 5.0, max_effort: 100.0}
  wrist_roll_joint: {max_velocity: 1.0, max_acceleration: 1.0, kp: 100.0, kv: 2.2, max_effort: 100.0}
  head_pan_joint: {max_velocity: 1.0, max_acceleration: 1.0, kp: 100.0, kv: 4.0, max_effort: 100.0}
  head_tilt_joint: {max_velocity: 1.0, max_acceleration: 1.0, kp: 100.0, kv: 4.0, max_effort: 100.0}

base:                             # base-frame velocity command limits
  max_linear_speed_mps: 0.2       # [MOVEIT] odom_x/odom_y max_velocity
  max_angular_speed_radps: 1.0    # [MOVEIT] odom_t max_velocity
  max_linear_acceleration_mps2: 0.2     # wheel 5.0 rad/s^2 x radius 0.04 m [MANIP]
  max_angular_acceleration_radps2: 1.5  # 2 x 0.2 m/s^2 / tread 0.266 m [MANIP]

gripper:
  kp_Nm_per_rad: 20.0
  kv_Nms_per_rad: 0.3             # damping ratio ~0.6 on the finger inertia; effort-mode closing 1-4 rad/s
  max_torque_Nm: 8.0              # Gazebo hrh gripper plugin max_torque [HSRB_DESC]
  max_velocity_radps: 3.0         # hand_motor_joint controller limit [MANIP]
  default_effort_N: 10.0          # per finger; estimate (real maximum not published)

camera:                           # head Xtion in simulation [ROS2DOC, HSRB_DESC]
  width_px: 640
  height_px: 480
  focal_px: 554.3827
  depth_range_m: [0.1, 9.2]       # clip near 0.1, point-cloud cutoff max 9.2
  # What the structured-light Xtion reports for the rendered depth
  # (world/robot/depth_model.py; numbers, sources, what is not modelled: docs/perception.md).
  # No Xtion-specific noise figures were at hand: the values are a Kinect v1's, the
  # same PrimeSense PS1080 design. Axial noise, the spread of the reported depth:
  # sigma_z = offset + quadratic (z - reference)^2 + angle / sqrt(z) theta^2 / (pi/2 - theta)^2
  # (Nguyen, Izadi, Lovell 2012); Khoshelham, Elberink 2012 give ~4 cm at 5 m alike.
  # Disparity f b / z (f = focal_px) in 1/8 px steps (Khoshelham, Elberink 2012;
  # Konolige, Mihelich, Kinect calibration); Smisek et al. 2011 measured 2.9 mm at 1 m.
  depth_model:
    enabled: true                     # false: the rendered depth (range limits only)
    sigma_offset_m: 0.0012            # Nguyen 2012: 1.9 mm at 1 m, 6.1 mm at 2 m
    sigma_quadratic_m_per_m2: 0.0019  # Nguyen 2012
    sigma_reference_depth_m: 0.4      # Nguyen 2012
    sigma_angle_m: 0.0001             # Nguyen 2012, grazing-angle term (at 1 m)
    baseline_m: 0.075                 # projector to IR camera, Kinect v1 7.5 cm (Khoshelham 2012)
    disparity_step_px: 0.125          # 1/8 px: depth steps 3.0 mm at 1 m, 12 mm at 2 m
    edge_jump_fraction: 0.03          # ours: a jump of 3 % of z (3 cm at 1 m) is an edge
    edge_width_px: 2                  # ours: 2 px without depth on each side of an edge
    max_incidence_deg: 80.0           # ours: no return at grazing angles beyond 80 deg

# Surfaces lower than this are low: their own pregrasp, base reach and primitives
# (skills/surface.py; the library's `surface: low` rules). The paper used a lower
# pregrasp for objects below 0.5 m; 0.55 m sits between the coffee table (0.42 m)
# and the dining table (0.74 m).
low_surface_below_m: 0.55

configurations:                   # [m] for arm_lift_joint, [rad] otherwise
  neutral: {arm_lift_joint: 0.0, arm_flex_joint: 0.0, arm_roll_joint: 0.0, wrist_flex_joint: -1.57, wrist_roll_joint: 0.0}   # [MOVEIT]
  go: {arm_lift_joint: 0.0, arm_flex_joint: 0.0, arm_roll_joint: -1.57, wrist_flex_joint: -1.57, wrist_roll_joint: 0.0}      # [MOVEIT]
  # Safe transport pose (the paper's retreat target): 'go', hand tucked in front of
  # the base at 0.67 m; back away from the table before folding (raising the lift
  # in it would bring the open fingers against the head).
  folded: {arm_lift_joint: 0.0, arm_flex_joint: 0.0, arm_roll_joint: -1.57, wrist_flex_joint: -1.57, wrist_roll_joint: 0.0}
  # Sideways grasp poses, one per surface (the paper's lower one for objects below
  # 0.5 m): palm horizontal (arm_flex + wrist_flex = -1.57), fingers closing
  # sideways; grasp point 0.81 m high, 0.48 m ahead of the base (dining) and
  # 0.49 m high, 0.69 m ahead (coffee table), 0.078 m left of the base axis.
  # Pregrasp per surface class (skills/pregrasp.py), palm forward (the sideways
  # grasp). High: grasp point 0.36 m ahead of the base at 0.86 m, elbow up, behind
  # a table edge 0.40 m or more away. Low: grasp point 0.53 m ahead at 0.62 m with
  # the arm tipped past horizontal (elbow down): at coffee-table height the arm
  # reaches 0.52-0.68 m ahead only on this branch. Found with the whole-body
  # server's reach check (docs/wholebody.md).
  pregrasp_high: {arm_lift_joint: 0.187, arm_flex_joint: -0.025, arm_roll_joint: 0.0, wrist_flex_joint: -1.546, wrist_roll_joint: 0.0}
  # Carrying a held object to a high surface (pick_and_place.yaml): pregrasp_high
  # with the lift 0.10 m higher, so an object held up to 0.15 m above its bottom
  # clears the table top while the base drives in.
  preplace_high: {arm_lift_joint: 0.287, arm_flex_joint: -0.025, arm_roll_joint: 0.0, wrist_flex_joint: -1.546, wrist_roll_joint: 0.0}
  pregrasp_low: {arm_lift_joint: 0.584, arm_flex_joint: -2.566, arm_roll_joint: 0.0, wrist_flex_joint: 0.995, wrist_roll_joint: 0.0}
  # On the way to pregrasp_low: the lift rises first with the arm up, so the arm's
  # swing forward and down passes above the objects on a low table.
  pregrasp_low_via: {arm_lift_joint: 0.584, arm_flex_joint: 0.0, arm_roll_joint: 0.0, wrist_flex_joint: -1.57, wrist_roll_joint: 0.0}
  pregrasp_dining_table: {arm_lift_joint: 0.16, arm_flex_joint: -0.4, arm_roll_joint: 0.0, wrist_flex_joint: -1.17, wrist_roll_joint: 0.0}
  pregrasp_coffee_table: {arm_lift_joint: 0.1, arm_flex_joint: -1.4, arm_roll_joint: 0.0, wrist_flex_joint: -0.17, wrist_roll_joint: 0.0}
  head_neutral: {head_pan_joint: 0.0, head_tilt_joint: 0.0}

# The whole-body server (world/wholebody/server.py, docs/wholebody.md). sigma_l / sigma_h
# are singular values of the arm's 3x5 position Jacobian at the grasp point; with
# them the base joins for the last ~5 cm of the arm's reach (calibration:
# docs/wholebody/calibrate_sigma.py). The original used 0.07 / 0.12 on its weighted
# 6x5 Jacobian.
wholebody:
  control_rate_hz: 100.0
  sigma_low: 0.06
  sigma_high: 0.12
  position_gain: 5.0
  orientation_gain: 2.0
  task_weights: [1.0, 1.0, 1.0, 0.1, 0.1, 0.1]
  max_hand_speed_mps: 0.15
  # The safety stop from what the HSR senses (world/wholebody/safety.py): the wrist
  # force's change since the goal started, the lift's and shoulder's servo
  # efforts, the base bumper. Calibrated on 32 grasp trials, normal against table
  # hits (docs/wholebody.md, "Safety stop"); configuration swings get higher limits.
  safety:
    moving: {wrist_force_N: 8.0, lift_effort_N: 18.0, flex_effort_Nm: 5.0, bumper_force_N: 5.0}
    configuration: {wrist_force_N: 45.0, lift_effort_N: 100.0, flex_effort_Nm: 40.0, bumper_force_N: 5.0}
    ease_back_s: 0.3        # after a stop, back to the pose of this long before
    ease_max_s: 0.5
    ease_speed_mps: 0.05
