# The pick-up with recoveries, shared by grasp_adaptive.yaml and
# pick_and_place_adaptive.yaml: grasp_approaches.yaml and 2 s of holding still
# inside a recover node whose branches answer each failure reason with the
# recovery tree beside this file (docs/failures.md lists them).
name: pick_with_recovery
description: Pick up with the approach chosen by context; recover by failure reason
success: held
root:
  recover: {attempts: 3}
  name: pick_up
  child:
    sequence: pick
    memory: true
    children:
      - include: ../grasp_approaches.yaml
        name: pick_up_once
      - skill: hold_steady     # a grip that will not last is a slip, recovered
  on:
    - failed_with: missed_grasp
      do: {include: missed_grasp.yaml}
    - failed_with: slip
      do: {include: slip.yaml}
    - failed_with: [collision, tracking_error, joint_limit, controller_error]
      do: {include: collision.yaml}
    - failed_with: [unreachable, predicted_collision, no_primitive]
      do: {include: unreachable.yaml}
    - failed_with: [not_detected, timeout]
      do: {include: not_detected.yaml}
