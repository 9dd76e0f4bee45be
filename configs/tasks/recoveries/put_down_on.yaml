# Put the held object down on the surface in front of the robot (after move_to
# brought it there: fetch.yaml, tidy_table.yaml): a free place on that surface
# (place_on: it looks at the surface and takes the first free spot of a row along
# its near edge), the arm to the preplace configuration before the base drives in,
# align, check the hold, place, retreat. A collision while placing is withdrawn
# from (the arm folded) and a place looked for again, the spots aside first.
name: put_down_on
description: Find a free place on the surface ahead, set the held object down, retreat
args:
  release_height_m: 0.0   # > 0 lets go of the object this far above the surface
success: placed
root:
  recover: {attempts: 2}
  name: put_down_with_recovery
  child:
    sequence: put_down_on
    memory: true
    children:
      - skill: place_on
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
  on:
    - failed_with: [collision, tracking_error, unreachable]
      name: put_down_clear
      do:
        sequence: withdraw_and_place
        memory: true
        children:
          # the arm folds first: held up in the preplace configuration the
          # object's top is in the head's view, the highest plane there, and
          # would be taken for the surface
          - skill: retreat
            name: back_off
            params: {lift_m: 0.0, back_m: 0.25, configuration: go}
          - skill: place_on
            name: place_on_again
            params: {lateral_m: [-0.15, 0.15, -0.30, 0.30, 0.0]}
          - skill: pregrasp
            name: preplace_again
            params: {high: preplace_high}
            in: {target: place_target}
          - skill: align
            name: align_again
            in: {target: place_target}
          - skill: object_held
            name: still_held_again
          - skill: place
            name: place_again
            params: {release_height_m: "{release_height_m}"}
          - skill: retreat
            name: retreat_again
