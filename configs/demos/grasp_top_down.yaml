# A top-down grasp demonstrated at the dining table (top 0.74 m), for the top_down
# and rim approaches (configs/approaches/): the palm faces down the whole way. The
# hand comes forward from above the table edge, high, and comes steadily down onto
# the approach point 0.10 m above the grasp point of a flat object (the sponge's
# top face at 0.754 m, the grasp point 0.752 m: the fingertips 4 mm above the table).
#
#   lucy demo record configs/demos/grasp_top_down.yaml --out configs/demos/grasp_top_down.csv
#   lucy primitive learn configs/demos/grasp_top_down.csv --out configs/primitives/top_down_grasp.yaml
#
# Frames and angles as in grasp_dining.yaml: the grasp frame in base_footprint
# (its x axis the approach direction), rpy_deg extrinsic x-y-z, R = Rz Ry Rx; the
# palm is held 85 deg down (90 is the Euler angles' gimbal lock, where roll and yaw
# of the recording would be ill-defined). Only the position is learned; the
# approach fixes the orientation at run time. One primitive serves both tables: the
# Hoffmann formulation keeps the shape for any start and goal.
name: grasp_top_down
description: >-
  Top-down grasp approach at the dining table (top 0.74 m), recorded by tracking an
  ArUco board: palm down, forward high over the table, then down onto the point
  above the object
scene: dining_table
object: sponge
object_placement: {x_from_near_edge_m: 0.15, y_m: 0.078, yaw_deg: 90.0}   # centre at x = 0.60 m
look_at_m: [0.52, 0.078, 0.86]     # the middle of the board's path
rate_hz: 30.0
seed: 0
board:
  dictionary: DICT_4X4_50
  markers: [4, 3]
  marker_length_m: 0.035
  separation_m: 0.007
  margin_m: 0.012
# The board is held where it is in the sideways demonstrations, 0.12 m above the
# grasp point, facing back towards the head camera and tilted 20 deg up: in the
# grasp frame pitched 85 deg down that is (-0.1195, 0, 0.0105) m, turned by
# rpy (155, 0, -90).
board_in_grasp: {xyz_m: [-0.1195, 0.0, 0.0105], rpy_deg: [155.0, 0.0, -90.0]}
path:
  # From above the table edge, palm down, forward and steadily down onto the point
  # above the object; never higher than the start, since at this table the palm-down
  # hand is near the top of the lift's range.
  - {t_s: 0.0, xyz_m: [0.450, 0.078, 0.905], rpy_deg: [0.0, 85.0, 0.0]}
  - {t_s: 1.5, xyz_m: [0.498, 0.079, 0.902], rpy_deg: [1.0, 84.0, 1.0]}
  - {t_s: 3.0, xyz_m: [0.545, 0.079, 0.892], rpy_deg: [1.5, 83.5, 1.5]}
  - {t_s: 4.5, xyz_m: [0.582, 0.078, 0.872], rpy_deg: [0.5, 84.5, 1.0]}
  - {t_s: 6.0, xyz_m: [0.600, 0.078, 0.852], rpy_deg: [0.0, 85.0, 0.0]}
