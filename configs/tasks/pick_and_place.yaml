# Pick and place: the paper's pick-up (grasp.yaml, included), then put the object
# down a little to the side on the same table and check that it stands.
name: pick_and_place
description: Pick up the object (grasp.yaml), set it down beside where it was, check it stands
args:
  correction: none      # grasp point: "none" = eq. 8 visible centroid, "extent" = box centre
success: placed
root:
  sequence: pick_and_place
  memory: true
  children:
    - include: grasp.yaml
      name: pick
      args: {correction: "{correction}"}
    - skill: place_target
    - skill: pregrasp
      name: preplace
      in: {target: place_target}
    - skill: align
      name: align_to_place
      in: {target: place_target}
    - skill: object_held
      name: still_held
    - skill: place
    - skill: retreat
      name: retreat_empty
