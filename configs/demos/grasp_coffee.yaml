# The paper's sideways grasp demonstrated at the low coffee table (top 0.42 m): a
# convex approach. The hand comes down early from the pregrasp, then moves forward
# almost level to the approach point 0.10 m behind the noodle box's centre (0.455 m
# = top 0.42 m + half its 0.07 m height). The paper found that the dining-table primitive does not serve this table
# (the shape of eq. 6 flips with g - y0); this demonstration gives it its own.
#
#   lucy demo record configs/demos/grasp_coffee.yaml --out configs/demos/grasp_coffee.csv
#   lucy primitive learn configs/demos/grasp_coffee.csv --out configs/primitives/sideways_grasp_coffee.yaml
#
# Frames and angles as in grasp_dining.yaml: the grasp frame in base_footprint,
# rpy_deg extrinsic x-y-z, nominal sideways grasp rpy 0, 0, 0.
name: grasp_coffee
description: >-
  Sideways grasp approach at the coffee table (top 0.42 m), recorded by tracking an
  ArUco board: down early, then forward level onto the object (convex in x-z)
scene: coffee_table
object: noodle_box
object_placement: {x_from_near_edge_m: 0.21, y_m: 0.078, yaw_deg: 0.0}   # centre at x = 0.66 m
look_at_m: [0.545, 0.078, 0.54]
rate_hz: 30.0
seed: 0
board:
  dictionary: DICT_4X4_50
  markers: [4, 3]
  marker_length_m: 0.035
  separation_m: 0.007
  margin_m: 0.012
# Held 0.12 m above the grasp point, facing the head camera, tilted 38 deg up (the
# camera looks down on this low path more steeply).
board_in_grasp: {xyz_m: [0.0, 0.0, 0.12], rpy_deg: [52.0, 0.0, -90.0]}
path:
  # From the low pregrasp (pregrasp_low: grasp point 0.53 m ahead at 0.62 m, the
  # arm tipped past horizontal) to the approach point 0.10 m behind the object's
  # centre: down early, then level and forward (convex in x-z). At coffee-table
  # height the arm reaches only 0.52-0.68 m ahead with the palm level, so the
  # approach is mostly a descent.
  - {t_s: 0.0, xyz_m: [0.530, 0.078, 0.620], rpy_deg: [0.0, -3.0, 0.0]}
  - {t_s: 1.5, xyz_m: [0.532, 0.079, 0.575], rpy_deg: [-1.0, -2.0, 2.0]}
  - {t_s: 3.0, xyz_m: [0.536, 0.079, 0.515], rpy_deg: [-1.5, -1.0, 2.0]}
  - {t_s: 4.5, xyz_m: [0.546, 0.078, 0.468], rpy_deg: [-0.5, 0.0, 1.0]}
  - {t_s: 6.0, xyz_m: [0.560, 0.078, 0.455], rpy_deg: [0.0, 0.0, 0.0]}
