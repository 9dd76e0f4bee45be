# Pick and place: the paper's pick-up (grasp.yaml, included), then put the object
# down beside where it was on the same table and check, from the camera, that it
# stands. The referee judges `placed`: released, upright, on the table, moved.
#
# Two choices differ from a literal "align, pregrasp, place" after the pick-up:
# - the arm goes to the pregrasp configuration *before* the base drives back to
#   the table: from the folded transport pose the held object would otherwise
#   sweep through the table's near edge (measured: the mug, 5 cm below the hand,
#   was knocked out of the gripper by the dining table's edge);
# - the grasp point is the fitted box centre (`correction: extent`) rather than
#   eq. 8's visible centroid: the centroid is biased towards the camera, so the
#   fingers close near the object's back and the grip that survives the lift
#   slips out during transport (measured: the mug, seed 0, left the gripper when
#   the base braked). `--arg correction=none` gives the paper's estimate.
name: pick_and_place
description: Pick up the object (grasp.yaml), set it down beside where it was, check it stands
args:
  correction: extent      # grasp point: "extent" = box centre, "none" = eq. 8 visible centroid
  place_forward_m: 0.0    # place point = pick-up point + this (forward, left) in the base frame
  place_left_m: -0.15
  release_height_m: 0.0   # > 0 lets go of the object this far above the surface
success: placed
root:
  sequence: pick_and_place
  memory: true
  children:
    - include: grasp.yaml
      name: pick
      args: {correction: "{correction}"}
    - skill: place_target
      params: {offset_m: ["{place_forward_m}", "{place_left_m}"]}
    - skill: pregrasp
      name: preplace
      params: {high: preplace_high}
      in: {target: place_target}
    - skill: align
      name: align_to_place
      in: {target: place_target}
    - skill: object_held
      name: still_held
    - skill: place
      params: {release_height_m: "{release_height_m}"}
    - skill: retreat
      name: retreat_empty
