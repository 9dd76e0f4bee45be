# Pick the object up again after a failed attempt: withdraw (lift the hand, back
# the base away, fold the arm), look at the table again, and do the rest of the
# pick-up (pick_from_target.yaml) with the next approach first. The parts of the
# recovery trees for missed grasps, slips and collisions.
name: pick_again
description: Withdraw, detect again, pick up with the next approach
args:
  correction: extent      # grasp point of the new detection: the fitted box centre
  lift_m: 0.05            # withdraw: the hand rises this much first [m]
  back_m: 0.25            # withdraw: the base backs away this far [m]
  table_margin_m: 0.003
  object_margin_m: 0.0
  tolerance_m: 0.01
  raise_grasp_m: 0.0
  felt_obstacle_m: 0.0
  reach_high_m: 0.60
  reach_low_m: 0.66
success: held
root:
  sequence: pick_again
  memory: true
  children:
    - selector: withdraw
      memory: true
      children:
        - skill: retreat
          name: lift_and_back
          params: {lift_m: "{lift_m}", back_m: "{back_m}"}
        # the hand may be pressed against the table or the object: lifting
        # then trips the safety stop, so back away without lifting
        - skill: retreat
          name: back_off
          params: {lift_m: 0.0, back_m: "{back_m}"}
    - timeout: {duration_s: 30.0}
      name: look_again
      child:
        retry: {attempts: 3}
        child:
          skill: detect
          # only on the table it was on: an object that fell to the floor or
          # onto the robot is not picked up from here (the arm would swing
          # into the table)
          params: {correction: "{correction}", same_surface_m: 0.05, recentre: true, find_edge: true}
    - include: pick_from_target.yaml
      args:
        table_margin_m: "{table_margin_m}"
        object_margin_m: "{object_margin_m}"
        tolerance_m: "{tolerance_m}"
        raise_grasp_m: "{raise_grasp_m}"
        felt_obstacle_m: "{felt_obstacle_m}"
        reach_high_m: "{reach_high_m}"
        reach_low_m: "{reach_low_m}"
