# Recovery from a missed grasp (the fingers closed on nothing): withdraw, detect
# again with the grasp point at the fitted box centre (eq. 8's visible centroid
# lies towards the camera), and grasp with the next feasible approach.
name: missed_grasp
description: Withdraw, detect again (box centre), grasp with the next approach
success: held
root:
  include: pick_again.yaml
  name: regrasp_centre
  args: {correction: extent}
