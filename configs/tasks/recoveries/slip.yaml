# Recovery from a slip (the object left the gripper after the grasp closed): the
# object fell back onto the table or beside it. Withdraw, look again over the
# table top down to its near edge (the extra tilt looks lower, where a dropped
# object lands), detect it, and grasp it with the next approach at its box centre.
# An object that fell to the floor is not found: perception segments objects on a
# table plane only, so that recovery ends not_detected (docs/failures.md).
name: slip
description: Withdraw, look where the object fell, grasp again with the next approach
success: held
root:
  include: pick_again.yaml
  name: regrasp_fallen
  args: {correction: extent, lift_m: 0.08}
