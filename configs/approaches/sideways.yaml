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
  # No width limit: the grasp point is on the near side of what is seen (eq. 8),
  # and the fingers close on that part of a wide object (the baseline grasps the
  # bowl by its near wall).
primitives: {high: grasp_dining, low: grasp_coffee}
offset_m: 0.10
grasp_point: visible_centroid
wrist_yaw: fixed
# When no pregrasp is found for the target: the baseline's, found with the reach
# check for each surface class.
pregrasp: {high: pregrasp_high, low: pregrasp_low}
