# The top-down pinch with the hand tilted further forward, 45 degrees below the
# horizontal: tilted, the hand stands further ahead of the wrist, for low objects
# the top-down grasp does not reach far from a high table's edge. Ranked before
# top_down in the trees: planned alone on the sponge's seeds of table1_approaches
# it grasped 10 / 10 on the coffee table and 8 / 10 on the dining table (the two
# others out of reach), top_down 10 and 6.
name: angled
description: >-
  Angled grasp: the hand tilted 45 degrees down closes across the short side of
  the box fitted to a low object, reaching further ahead than the top-down grasp
orientation: angled
pitch_deg: 45.0
when:
  max_height_m: 0.12
  max_width_m: 0.12
primitives: {any: grasp_top_down}
# The pregrasp level with the approach point, 5 cm behind it: on the dining table
# a pregrasp 5 cm higher needs the arm lift at its top (no pregrasp found for the
# sponge 0.2 m from the edge); the straight move in goes down 4 cm.
pregrasp_back_m: 0.05
pregrasp_up_m: 0.0
offset_m: 0.04
insert: vertical
grasp_point: top_face
depth_m: 0.02
min_height_above_table_m: 0.013
wrist_yaw: box_yaw
