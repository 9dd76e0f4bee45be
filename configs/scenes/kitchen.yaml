# A kitchen-dining room (issue #18): the dining table (objects.yaml
# tables.dining_table: top 0.74 m, 1.20 x 0.80 m) with a chair at one end and one
# behind it, a
# counter along the right wall (a block 0.60 m deep, 1.80 m long; its top at
# 0.74 m, the dining table's height: a kitchen counter is usually 0.85-0.90 m,
# which the robot's place configurations were not tuned for) and a cabinet by
# the door, inside 4.5 x 4.6 m of walls. The robot starts by the door.
#
# Places, 0.6 m from each surface's near edge (the arm swings to its preplace
# configuration there before `align` drives in): `dining_table` at x = 0.25
# facing +x; `counter` at y = -1.1 facing -y.
name: kitchen
description: "Kitchen-dining room: dining table with chairs, counter, cabinet; objects to fetch"
table:
  standoff_m: 0.6             # its place: 0.6 m from the near edge (move_to)
  name: dining_table
  top_height_m: 0.74
  top_size_m: [0.80, 1.20]
  top_thickness_m: 0.03
  leg_width_m: 0.05
  center_xy_m: [1.25, 0.2]
  friction: 0.7
  rgba: [0.55, 0.36, 0.2, 1.0]
furniture:
  - name: counter
    kind: block
    size_m: [0.60, 1.80, 0.74]
    center_xy_m: [1.3, -2.0]
    yaw_deg: -90.0
    rgba: [0.82, 0.82, 0.78, 1.0]
  - name: chair_left
    kind: block
    size_m: [0.45, 0.45, 0.45]
    center_xy_m: [1.25, 1.15]
    surface: false
    rgba: [0.45, 0.3, 0.2, 1.0]
  - name: chair_far
    kind: block
    size_m: [0.45, 0.45, 0.45]
    center_xy_m: [1.95, -0.1]
    surface: false
    rgba: [0.45, 0.3, 0.2, 1.0]
  - name: cabinet
    kind: block
    size_m: [0.5, 0.9, 0.9]
    center_xy_m: [-0.95, 1.4]
    surface: false
    rgba: [0.7, 0.68, 0.6, 1.0]
walls:
  size_m: [4.5, 4.6]
  center_xy_m: [0.95, -0.2]
  height_m: 2.4
objects:
  # Clutter beside the object to fetch, and one object already on the counter.
  - {object: cup, on: dining_table, x_from_near_edge_m: [0.08, 0.30], y_m: [-0.45, 0.45]}
  - {object: noodle_box, on: dining_table, x_from_near_edge_m: [0.08, 0.30], y_m: [-0.45, 0.45]}
  - {object: salt_box, on: counter, x_from_near_edge_m: [0.15, 0.45], y_m: [-0.75, 0.75]}
placement:
  # The object to fetch: the dining table's region of dining_table.yaml.
  x_from_near_edge_m: [0.06, 0.30]
  y_m: [-0.25, 0.25]
  settle_s: 1.0
robot_start:
  x_m: -0.8
  y_m: -0.6
  yaw_deg: 0.0
  configuration: go
  head_pan_rad: 0.0
  head_tilt_rad: -0.45
  gripper_width_m: 0.1
pregrasp_configuration: pregrasp_dining_table
overview_camera:
  pos_m: [-1.1, 1.9, 2.7]
  target_m: [1.0, -0.6, 0.5]
  fovy_deg: 60.0
floor_size_m: [6.0, 6.0]
# MuJoCo's no-slip solver (docs/world.md, "Physics"): a room's carries last
# 10-25 s with turns, and the soft friction's slow creep walked a stress ball and a
# duct tape roll out of a steady grip on the way (5 of the first 60 fetches).
physics:
  noslip_iterations: 5
