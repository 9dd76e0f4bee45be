# The paper's pick-up as published (Mitrevski et al.; ../shared/METHOD.md section
# 3), for configs/campaigns/table1_paper.yaml: detect (repeated until found),
# align the base, move the arm to the surface's hand-set pregrasp configuration
# (pregrasp_dining_table / pregrasp_coffee_table in configs/robots/hsrb.yaml, the
# arm swung there directly), execute the grasp primitive with whole-body motion,
# close, retreat. The grasp point is the visible points' centroid (eq. 8), the
# orientation the fixed sideways one. Nothing is retried.
#
# It differs from configs/tasks/grasp.yaml (Lucy's baseline) only in the pregrasp:
# Lucy's pregrasp_high / pregrasp_low were found with the whole-body server's reach
# check, and the low one is reached through pregrasp_low_via.
name: grasp_paper
description: The paper's pick-up, with its two hand-set pregrasp configurations
args:
  correction: none      # grasp point: "none" = eq. 8 visible centroid, "extent" = box centre
success: held
root:
  sequence: pick_up
  memory: true
  children:
    - timeout: {duration_s: 30.0}
      name: find
      child:
        retry: {attempts: 5}
        child:
          skill: detect
          params: {correction: "{correction}"}
    - skill: align
    - skill: pregrasp
      params:
        high: pregrasp_dining_table
        low: pregrasp_coffee_table
        low_via: null
    - skill: grasp
    - skill: retreat
    - skill: object_held
