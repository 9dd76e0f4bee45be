# Angled down by 45 degrees onto the near rim of an object wider than the
# opening (a bowl): the fingers close on the rim's wall.
#
# Not in the shipped trees: it does not work end to end (docs/approaches.md,
# "What is measured, and what is not done"): planned alone its insert leaves the
# arm's reach, and as written the fingers close along the rim, not across its
# wall. sideways_wall takes the bowl instead.
name: rim
description: >-
  Rim grasp: the hand tilted 45 degrees down closes on the near rim of an open
  object wider than the gripper's opening, such as a bowl
orientation: angled
pitch_deg: 45.0
when:
  max_height_m: 0.15
  min_width_m: 0.13
primitives: {any: grasp_top_down}
# The computed pregrasp: the hand this far behind and above the approach point.
pregrasp_back_m: 0.06
pregrasp_up_m: 0.05
offset_m: 0.08
grasp_point: rim
depth_m: 0.015
min_height_above_table_m: 0.013
wrist_yaw: fixed
