# The sideways grasp with the hand tilted 20 degrees down about the finger axis
# (the fingers still close horizontally): on a far reach over a high table the
# forearm, which lies level with a level hand, then stays above the table top.
name: sideways_tilted
description: >-
  Sideways grasp with the palm tilted 20 degrees down: the fingers close
  horizontally across the object, the forearm above the table on a far reach
orientation: angled
pitch_deg: 20.0
when:
  min_height_m: 0.03
  max_width_m: 0.13
primitives: {high: grasp_dining, low: grasp_coffee}
offset_m: 0.10
grasp_point: box_centre
max_depth_m: 0.06
min_height_above_table_m: 0.03
wrist_yaw: fixed
