# The paper's grasping experiment (Mitrevski et al., Table 1): detect the object,
# align the base, move the arm to the pregrasp configuration of the surface,
# execute the grasp primitive with whole-body motion, close, retreat to a safe
# configuration. As in the paper's protocol, detection is repeated until the
# object is found (bounded here); nothing else is retried: this is the baseline.
name: grasp
description: Detect, align, pregrasp, grasp with whole-body motion, retreat (the paper's pick-up)
args:
  correction: none      # grasp point: "none" = eq. 8 visible centroid, "extent" = box centre
  min_grasp_height_m: 0.0   # grasp no lower than this above the table (0: as detected)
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
    - skill: grasp
      params: {min_height_above_table_m: "{min_grasp_height_m}"}
    - skill: retreat
    - skill: object_held
