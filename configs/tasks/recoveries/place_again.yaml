# Recovery when the placed object fell over (knocked_over) or left the gripper on
# the way (slip): pick it up again where it now lies (pick_again.yaml: withdraw,
# detect, the next approach) and set it down again where it was found.
name: place_again
description: Pick the object up again where it lies and set it down there
success: placed
root:
  sequence: place_again
  memory: true
  children:
    - include: pick_again.yaml
      name: pick_again
    - include: put_down.yaml
      name: put_down_again
      args: {place_left_m: 0.0}
