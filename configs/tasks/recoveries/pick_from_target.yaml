# The rest of a pick-up once the object is seen (a recovery's last part): align the
# base to the detection, plan the grasp approach again, pregrasp, grasp, retreat,
# check the hold and keep still 2 s watching it. Included by the recovery trees beside it; on its own it needs a
# detection on the blackboard (target_pose).
name: pick_from_target
description: Align to the detected object, plan the approach, grasp, retreat, check the hold
args:
  prefer_untried: true    # rank approaches not yet tried in this run first
  table_margin_m: 0.003   # predicted-collision margin to the perceived table [m]
  object_margin_m: 0.0    # ... to the object's box [m]
  tolerance_m: 0.01       # the planner's reach tolerance along the path [m]
  raise_grasp_m: 0.0      # grasp this much higher on the object [m]
  felt_obstacle_m: 0.0    # a cube this wide where the wrist felt a collision [m]
  reach_high_m: 0.60      # align: the target this far ahead of the base, high table [m]
  reach_low_m: 0.66       # ... low table [m]
success: held
root:
  sequence: pick_from_target
  memory: true
  children:
    - skill: align
      params: {reach_high_m: "{reach_high_m}", reach_low_m: "{reach_low_m}"}
    - skill: plan_grasp
      params:
        approaches: [sideways, sideways_wall_tilted, sideways_wall, sideways_tilted, angled, top_down]
        prefer_untried: "{prefer_untried}"
        table_margin_m: "{table_margin_m}"
        object_margin_m: "{object_margin_m}"
        tolerance_m: "{tolerance_m}"
        raise_grasp_m: "{raise_grasp_m}"
        felt_obstacle_m: "{felt_obstacle_m}"
    - skill: pregrasp
    - skill: grasp
    - skill: retreat
    - skill: object_held
    - skill: hold_steady
