# Palm down from above, fingers closing across the object's short side: for
# objects too low for the sideways grasp (the sponge, the e-stop), the paper's
# future work. The primitive comes down from above the object.
name: top_down
description: >-
  Top-down grasp: the palm faces down, the fingers close across the short side
  of the box fitted to the object; for flat and low objects
orientation: top_down
# The palm tilted 30 deg forward from straight down: straight down at the dining
# table needs the wrist at its limit or the lift at its top (the reach check finds
# nothing else), and the arm cannot follow a path from there; at 15 deg the path
# still needed the lift at its top for the sponge on the dining table (tilted
# further, the wrist stands 2 cm lower over the grasp point).
pitch_deg: 60.0
when:
  max_height_m: 0.12
  max_width_m: 0.12
primitives: {any: grasp_top_down}
# The computed pregrasp: the hand this far behind and above the approach point.
pregrasp_back_m: 0.05
pregrasp_up_m: 0.05
offset_m: 0.05
# Straight down onto the grasp point: the hand turned to the box's yaw would move
# sideways to the base along its tilted axis, which the arm alone cannot do while
# holding the orientation (the server stalled 1 cm short of the sponge).
insert: vertical
grasp_point: top_face
depth_m: 0.02
# The grasp point's lowest; plan_grasp raises it until the closing fingertips are
# 1 mm above the seen table (they swing down as they close).
min_height_above_table_m: 0.013
wrist_yaw: box_yaw
