# sideways_wall.yaml with the hand tilted 20 degrees down about the finger axis, as
# sideways_tilted.yaml tilts sideways.yaml: the forearm above a high table's top
# on a far reach.
name: sideways_wall_tilted
description: >-
  Near-wall grasp of an object wider than the opening with the palm tilted 20
  degrees down: the forearm above the table on a far reach
orientation: angled
pitch_deg: 20.0
when:
  min_height_m: 0.03
  min_width_m: 0.13
primitives: {high: grasp_dining, low: grasp_coffee}
offset_m: 0.10
grasp_point: visible_centroid
min_height_above_table_m: 0.03
wrist_yaw: fixed
