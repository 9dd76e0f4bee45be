# Fault injection: the dining table with a glass shelf standing on it between the
# robot and the objects. The shelf is transparent (alpha 0), so the head camera's
# depth does not see it, as real RGB-D sensors do not see glass: perception plans
# a grasp as usual and the hand meets the shelf on the way (a collision).
extends: dining_table
name: dining_table_glass_shelf
description: "Dining table with an invisible 5 cm glass shelf across its near edge"
obstacles:
  - {name: glass_shelf, size_m: [0.12, 1.0, 0.05], center_xy_m: [-0.30, 0.0], rgba: [0.8, 0.9, 1.0, 0.0]}
