# Put the held object down beside where it was picked up and check that it stands
# (the second half of pick_and_place.yaml, for the adaptive pick-and-place and its
# recoveries): place target, arm to the preplace configuration before the base
# drives back, align, check the hold, place, retreat.
name: put_down
description: Set the held object down beside where it was, check it stands, retreat
args:
  place_forward_m: 0.0
  place_left_m: -0.15
  release_height_m: 0.0
success: placed
root:
  sequence: put_down
  memory: true
  children:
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
