# The paper's sideways grasp demonstrated at the dining table (top 0.74 m): a concave
# approach. The hand comes forward from the pregrasp, stays high while it crosses the
# table edge (x = 0.45 m in the robot's base frame), then comes down and levels off at
# the approach point 0.10 m behind the noodle box's centre (0.775 m = top 0.74 m
# + half its 0.07 m height).
#
# Record it and learn the primitive (docs/demonstrations.md):
#   lucy demo record configs/demos/grasp_dining.yaml --out configs/demos/grasp_dining.csv
#   lucy primitive learn configs/demos/grasp_dining.csv --out configs/primitives/sideways_grasp_dining.yaml
#
# Frames: the path is the grasp frame in base_footprint (x forward, y left, z up; at
# the sideways grasp its x axis is the approach direction and z points up, so the
# nominal orientation is rpy 0, 0, 0). Orientations are rpy_deg: extrinsic x-y-z
# Euler angles in degrees, R = Rz(yaw) Ry(pitch) Rx(roll).
name: grasp_dining
description: >-
  Sideways grasp approach at the dining table (top 0.74 m), recorded by tracking an
  ArUco board: forward over the table edge, then down and level onto the object
  (concave in x-z)
scene: dining_table
object: noodle_box
object_placement: {x_from_near_edge_m: 0.15, y_m: 0.078, yaw_deg: 0.0}   # centre at x = 0.60 m
look_at_m: [0.43, 0.078, 0.84]     # the middle of the board's path
rate_hz: 30.0
seed: 0
board:
  dictionary: DICT_4X4_50
  markers: [4, 3]                 # columns, rows
  marker_length_m: 0.035
  separation_m: 0.007
  margin_m: 0.012
# The board is held 0.12 m above the grasp point (clear of the object at the end),
# facing back towards the head camera and tilted 20 deg up: its x axis points to the
# robot's right, its face (z) backwards and up.
board_in_grasp: {xyz_m: [0.0, 0.0, 0.12], rpy_deg: [70.0, 0.0, -90.0]}
path:
  # From the high pregrasp (configs/robots/hsrb.yaml pregrasp_high: grasp point
  # 0.36 m ahead at 0.86 m) to the approach point 0.10 m behind the object's
  # centre (the grasp skill then moves straight in): up a little over the table
  # edge, then down and level (concave in x-z).
  - {t_s: 0.0, xyz_m: [0.360, 0.078, 0.860], rpy_deg: [0.0, 3.0, 0.0]}
  - {t_s: 1.5, xyz_m: [0.395, 0.080, 0.874], rpy_deg: [1.0, 2.0, 2.0]}
  - {t_s: 3.0, xyz_m: [0.440, 0.079, 0.866], rpy_deg: [1.5, 1.5, 2.0]}
  - {t_s: 4.5, xyz_m: [0.478, 0.078, 0.826], rpy_deg: [0.5, 1.0, 1.0]}
  - {t_s: 6.0, xyz_m: [0.500, 0.078, 0.775], rpy_deg: [0.0, 0.0, 0.0]}
