# Recovery from an unreachable or predicted-colliding plan (nothing has moved, or
# the base could not get where it should): back away, detect again, and align
# from another base pose (the object 5 cm nearer), then plan again.
name: unreachable
description: Back away, detect again, align from another base pose, plan and grasp
success: held
root:
  include: pick_again.yaml
  name: realign
  args: {lift_m: 0.0, back_m: 0.15, reach_high_m: 0.55, reach_low_m: 0.61}
