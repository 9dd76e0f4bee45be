# Fault injection: the coffee table with a glass shelf standing on it between the
# robot and the objects, as dining_table_glass_shelf.yaml: transparent (alpha 0),
# so the head camera's depth does not see it; the sideways hand meets it on the way
# in (a collision), a hand coming down from above passes over it.
extends: coffee_table
name: coffee_table_glass_shelf
description: "Coffee table with an invisible 5 cm glass shelf across its near edge"
obstacles:
  - {name: glass_shelf, size_m: [0.10, 1.0, 0.05], center_xy_m: [-0.20, 0.0], rgba: [0.8, 0.9, 1.0, 0.0]}
