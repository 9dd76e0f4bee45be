# Recovery from a collision (a safety stop; the server has already eased off):
# withdraw, detect again, and plan with more clearance: the grasp 4 cm higher on
# the object (more room under the hand and forearm, where an unseen ledge or the
# table edge is met), 2 cm to the table and 1 cm to the object, so the approach
# that hit, and any that pass as close, is not chosen. Where the wrist felt the
# collision (the hand's position when the safety stop came, in the failure's
# facts) a 6 cm cube becomes an obstacle for the new plan: what the camera did not
# see (glass) but the arm touched.
name: collision
description: Withdraw, detect again, grasp with an approach with more clearance
success: held
root:
  include: pick_again.yaml
  name: regrasp_clear
  args:
    table_margin_m: 0.02
    object_margin_m: 0.01
    raise_grasp_m: 0.04
    felt_obstacle_m: 0.06
    back_m: 0.30
