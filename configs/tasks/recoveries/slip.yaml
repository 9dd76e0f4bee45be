# Recovery from a slip (the object left the gripper after the grasp closed): the
# object fell back onto the table or beside it. Withdraw (lifting 8 cm), look
# again at the table, detect it, and grasp it with the next approach at its box
# centre. An object that fell off the table (to the floor, or onto the robot's
# base) is not taken: detect refuses an object on another surface than the one it
# was found on (same_surface_m), and the recovery ends not_detected
# (docs/failures.md). Picking it up from the floor was tried and left out: the
# object lies by the table's foot, the arm going down meets the table top, which
# the planner does not know as an obstacle when the floor is the surface.
name: slip
description: Withdraw, look where the object fell, grasp again with the next approach
success: held
root:
  include: pick_again.yaml
  name: regrasp_fallen
  args: {correction: extent, lift_m: 0.08}
