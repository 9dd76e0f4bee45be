# Recovery from a missed grasp (the fingers closed on nothing): withdraw, detect
# again (the target's position the fitted box centre; the shipped approaches take
# their grasp point from the box already, an approach with eq. 8's visible
# centroid takes the centre here), and grasp with the next feasible approach.
name: missed_grasp
description: Withdraw, detect again (box centre), grasp with the next approach
success: held
root:
  include: pick_again.yaml
  name: regrasp_centre
  args: {correction: extent}
