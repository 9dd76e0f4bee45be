# Recovery when the object was not found: look around with the head (left, then
# right), then move the base (back 0.3 m, for a wider view) and look again; then
# do the rest of the pick-up. After an earlier detection (this recovery answering
# a later failure), only an object on the same table is taken.
name: not_detected
description: Look around with the head, then move the base and look again; then pick up
success: held
root:
  sequence: look_around
  memory: true
  children:
    - selector: find_elsewhere
      memory: true
      children:
        - skill: detect
          name: look_left
          params: {pan_rad: 0.5, same_surface_m: 0.05, recentre: true, find_edge: true}
        - skill: detect
          name: look_right
          params: {pan_rad: -0.5, same_surface_m: 0.05, recentre: true, find_edge: true}
        - sequence: step_back_and_look
          memory: true
          children:
            - skill: retreat
              name: step_back
              params: {lift_m: 0.0, back_m: 0.30}
            - skill: detect
              name: look_wide
              params: {tilts_rad: [-0.35, -0.55, -0.75, -0.95], same_surface_m: 0.05, recentre: true, find_edge: true}
    - include: pick_from_target.yaml
