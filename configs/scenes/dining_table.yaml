# A dining room: a 4-seat dining table (objects.yaml tables.dining_table: top 0.74 m,
# 1.20 x 0.80 m top, 0.03 m thick) with the robot standing in front of its long side.
# World frame: the robot starts at the origin facing +x; the table's near edge is at x = 0.45.
name: dining_table
description: "Dining table, top at 0.74 m; the robot starts 0.45 m from its edge"
table:
  top_height_m: 0.74
  top_size_m: [0.80, 1.20]          # depth (towards +x) x width
  top_thickness_m: 0.03
  leg_width_m: 0.05
  center_xy_m: [0.85, 0.0]
  friction: 0.7
  rgba: [0.55, 0.36, 0.2, 1.0]
placement:
  # Depth 0.06-0.30 m from the edge: objects near the edge are in arm reach once the
  # base is aligned at the table; the far ones need the base to move in (docs/world.md).
  x_from_near_edge_m: [0.06, 0.30]
  y_m: [-0.25, 0.25]
  settle_s: 1.0
robot_start:
  x_m: 0.0
  y_m: 0.0
  yaw_deg: 0.0
  configuration: go
  head_pan_rad: 0.0
  head_tilt_rad: -0.45              # looks at the middle of the placement region
  gripper_width_m: 0.1
pregrasp_configuration: pregrasp_dining_table
overview_camera:
  pos_m: [0.3, 1.9, 1.7]
  target_m: [0.6, 0.0, 0.6]
  fovy_deg: 45.0
