# A living room (issue #18): the coffee table (objects.yaml tables.coffee_table:
# top 0.42 m, 1.00 x 0.55 m) with the objects to tidy, a sofa behind it, a long
# side table along the left wall (the WRS long table: top 0.40 m, 1.20 x 0.40 m)
# and an armchair by the door, inside 5 x 5 m of walls. The robot starts by the
# door, 2.2 m from the coffee table. World frame: x along the room, z up.
#
# Each surface has a place in front of its near edge (its frame's -x side), facing
# it, 0.6 m from the edge (the arm swings to its preplace configuration there
# before `align` drives in): `coffee_table` at x = 0.325, `side_table` at y = 1.1
# facing +y.
name: living_room
description: "Living room: coffee table, long side table, sofa, armchair; three objects to tidy"
table:
  standoff_m: 0.6             # its place: 0.6 m from the near edge (move_to)
  name: coffee_table
  top_height_m: 0.42
  top_size_m: [0.55, 1.00]
  top_thickness_m: 0.03
  leg_width_m: 0.05
  center_xy_m: [1.2, 0.0]
  friction: 0.7
  rgba: [0.35, 0.25, 0.18, 1.0]
furniture:
  - name: side_table
    kind: table
    size_m: [0.40, 1.20, 0.40]
    center_xy_m: [0.3, 1.9]
    yaw_deg: 90.0
    top_thickness_m: 0.02
    leg_width_m: 0.04
    rgba: [0.6, 0.5, 0.38, 1.0]
  - name: sofa
    kind: block
    size_m: [0.85, 2.0, 0.38]
    center_xy_m: [2.45, 0.0]
    surface: false
    rgba: [0.3, 0.35, 0.5, 1.0]
  - name: sofa_back
    kind: block
    size_m: [0.2, 2.0, 0.75]
    center_xy_m: [2.98, 0.0]
    surface: false
    rgba: [0.3, 0.35, 0.5, 1.0]
  - name: armchair
    kind: block
    size_m: [0.7, 0.7, 0.45]
    center_xy_m: [-0.6, -1.9]
    surface: false
    rgba: [0.45, 0.3, 0.3, 1.0]
walls:
  size_m: [5.0, 5.0]
  center_xy_m: [0.75, 0.0]
  height_m: 2.4
objects:
  - {object: mug, on: coffee_table, x_from_near_edge_m: [0.08, 0.30], y_m: [-0.38, 0.38]}
  - {object: noodle_box, on: coffee_table, x_from_near_edge_m: [0.08, 0.30], y_m: [-0.38, 0.38]}
  - {object: cup, on: coffee_table, x_from_near_edge_m: [0.08, 0.30], y_m: [-0.38, 0.38]}
placement:
  # The trial's object (one of the three above; the other two are placed by
  # `objects`): the coffee table's region of coffee_table.yaml, a little narrower.
  x_from_near_edge_m: [0.08, 0.30]
  y_m: [-0.25, 0.25]
  settle_s: 1.0
robot_start:
  x_m: -0.9
  y_m: -0.9
  yaw_deg: 0.0
  configuration: go
  head_pan_rad: 0.0
  head_tilt_rad: -0.7
  gripper_width_m: 0.1
pregrasp_configuration: pregrasp_coffee_table
overview_camera:
  pos_m: [-1.2, -2.3, 2.6]
  target_m: [0.9, 0.3, 0.3]
  fovy_deg: 60.0
floor_size_m: [6.0, 6.0]
# MuJoCo's no-slip solver (docs/world.md, "Physics"): a room's carries last
# 10-25 s with turns, and the soft friction's slow creep walked a stress ball and a
# duct tape roll out of a steady grip on the way (5 of the first 60 fetches).
physics:
  noslip_iterations: 5
