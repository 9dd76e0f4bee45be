# Pick and place with approaches and recoveries (issue #16): the pick-up of
# grasp_adaptive.yaml (recoveries/pick_with_recovery.yaml), then the put-down of
# pick_and_place.yaml inside a recover node: an object that falls over when
# placed (knocked_over) or drops on the way (slip) is picked up again and set
# down again; a collision while placing is withdrawn from and the put-down
# planned again. The referee judges `placed`.
#
#   lucy run configs/tasks/pick_and_place_adaptive.yaml --scene dining_table --object mug --seed 101
name: pick_and_place_adaptive
description: Pick up and put down with the approach chosen by context; recover by failure reason
args:
  place_forward_m: 0.0    # place point = pick-up point + this (forward, left) in the base frame
  place_left_m: -0.15
  release_height_m: 0.0   # > 0 lets go of the object this far above the surface
success: placed
root:
  sequence: pick_and_place
  memory: true
  children:
    - include: recoveries/pick_with_recovery.yaml
    - recover: {attempts: 2}
      name: place_with_recovery
      child:
        include: recoveries/put_down.yaml
        args:
          place_forward_m: "{place_forward_m}"
          place_left_m: "{place_left_m}"
          release_height_m: "{release_height_m}"
      on:
        - failed_with: [knocked_over, slip]
          do: {include: recoveries/place_again.yaml}
        - failed_with: [collision, tracking_error, unreachable]
          name: put_down_clear
          do:
            sequence: withdraw_and_place
            memory: true
            children:
              - skill: retreat
                name: back_off
                params: {lift_m: 0.0, back_m: 0.25, configuration: preplace_high}
              - include: recoveries/put_down.yaml
                args: {place_left_m: 0.0}
