# The sideways grasp onto the near wall of an object wider than the gripper's
# opening (a bowl): the fingers cannot close around its centre, so the grasp point
# is eq. 8's mean of the visible points, which lies towards the camera, and the
# fingers close on the part of the wall nearest the robot (the baseline's grasp of
# the bowl, 10 / 10 on the coffee table in table1_approaches before the box centre).
name: sideways_wall
description: >-
  Sideways grasp of the near wall of an object wider than the opening: palm
  forward, fingers closing on the part of it nearest the robot
orientation: sideways
when:
  min_height_m: 0.03
  min_width_m: 0.13           # only what the fingers cannot close around
primitives: {high: grasp_dining, low: grasp_coffee}
offset_m: 0.10
grasp_point: visible_centroid
min_height_above_table_m: 0.03
wrist_yaw: fixed
pregrasp: {high: pregrasp_high, low: pregrasp_low}
