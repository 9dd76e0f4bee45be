# Recovery from an unreachable or predicted-colliding plan (nothing has moved, or
# the base could not get where it should): back away, detect again, align again
# and plan with the checks relaxed to what the whole-body controller can still do.
# The planner checks the path with the arm alone and a 1 cm reach tolerance, while
# the controller moves the base when the arm nears a singularity: most refusals
# are paths that leave the arm-only reach by 1-2 cm (measured in table1_recovery:
# 111 of 118 realigned plans failed again for that reason with the base pose
# changed). So the second plan allows 2.5 cm and no table margin beyond contact.
name: unreachable
description: Back away, detect again, align, plan with the controller's margins, grasp
success: held
root:
  include: pick_again.yaml
  name: realign
  args: {lift_m: 0.0, back_m: 0.15, tolerance_m: 0.025, table_margin_m: 0.0}
