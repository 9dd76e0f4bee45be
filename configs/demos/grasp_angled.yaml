# An angled grasp demonstrated at the dining table (top 0.74 m), for the angled
# approach (configs/approaches/angled.yaml): the hand tilted 45 deg down the whole
# way. It comes forward over the table edge about level with the approach point,
# where the angled approach's computed pregrasp puts it, and ends on the approach
# point 0.04 m above the grasp point of a flat object (the sponge's, 0.77 m: the
# closing fingertips 1 mm above the table).
#
#   lucy demo record configs/demos/grasp_angled.yaml --out configs/demos/grasp_angled.csv
#   lucy primitive learn configs/demos/grasp_angled.csv --out configs/primitives/angled_grasp.yaml
#
# Frames and angles as in grasp_dining.yaml: the grasp frame in base_footprint
# (its x axis the approach direction), rpy_deg extrinsic x-y-z, R = Rz Ry Rx. Only
# the position is learned; the approach fixes the orientation at run time.
name: grasp_angled
description: >-
  Angled grasp approach at the dining table (top 0.74 m), recorded by tracking an
  ArUco board: the hand 45 deg down, forward over the table about level, onto the
  point above the object
scene: dining_table
object: sponge
object_placement: {x_from_near_edge_m: 0.15, y_m: 0.078, yaw_deg: 90.0}   # centre at x = 0.60 m
look_at_m: [0.50, 0.078, 0.88]     # the middle of the board's path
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
# grasp frame pitched 45 deg down that is (-0.0849, 0, 0.0849) m, turned by
# rpy (115, 0, -90).
board_in_grasp: {xyz_m: [-0.0849, 0.0, 0.0849], rpy_deg: [115.0, 0.0, -90.0]}
path:
  # From over the table edge, forward about level (a hand held by a person wavers
  # by millimetres), onto the point above the object.
  - {t_s: 0.0, xyz_m: [0.440, 0.078, 0.816], rpy_deg: [0.0, 45.0, 0.0]}
  - {t_s: 1.5, xyz_m: [0.485, 0.079, 0.819], rpy_deg: [1.0, 44.0, 1.0]}
  - {t_s: 3.0, xyz_m: [0.530, 0.079, 0.818], rpy_deg: [1.5, 44.5, 1.5]}
  - {t_s: 4.5, xyz_m: [0.572, 0.078, 0.815], rpy_deg: [0.5, 45.5, 1.0]}
  - {t_s: 6.0, xyz_m: [0.600, 0.078, 0.812], rpy_deg: [0.0, 45.0, 0.0]}
