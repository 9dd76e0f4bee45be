# The paper's grasp (Mitrevski et al.): palm forward, fingers closing horizontally,
# the primitive recorded at each table ending 10 cm behind the object, then a
# straight move in. For objects the fingers can close around from the side.
name: sideways
description: >-
  The paper's sideways grasp: palm facing forward, fingers closing horizontally
  across the object as seen from the robot
orientation: sideways
when:
  min_height_m: 0.03          # lower objects: the hand would meet the table
  # Objects the fingers can close around (the opening is 0.137 m); a wider one
  # (the bowl) is grasped by its near wall (sideways_wall.yaml).
  max_width_m: 0.13
primitives: {high: grasp_dining, low: grasp_coffee}
offset_m: 0.10
# The centre of the box fitted to the visible points, not eq. 8's mean of them,
# which lies 2-4 cm nearer the robot and closes the fingers on a chord at the
# front of round objects (docs/perception.md; table1_plus measured the change on
# the baseline). No deeper than 6 cm behind the box's near face: the palm is
# 6.5 cm behind the grasp point. At least 3 cm above the table: the hand's lower
# parts reach 2 cm below the grasp point.
grasp_point: box_centre
max_depth_m: 0.06
min_height_above_table_m: 0.03
wrist_yaw: fixed
# When no pregrasp is found for the target: the baseline's, found with the reach
# check for each surface class.
pregrasp: {high: pregrasp_high, low: pregrasp_low}
