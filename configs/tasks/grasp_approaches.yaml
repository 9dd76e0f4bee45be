# Pick-up with the grasp approach chosen by context (issue #15): after alignment,
# plan_grasp plans each listed approach of configs/approaches/ that applies to what
# was seen (sideways, its near-wall variant, angled, top-down), checks each with the
# whole-body kinematics and the sweep of the robot's collision geoms against the
# perceived table and object, and picks the first feasible one; pregrasp and grasp
# then follow its plan. A predicted failure ends the trial before anything moves
# (no recovery here).
#
#   lucy run configs/tasks/grasp_approaches.yaml --scene dining_table --object sponge --seed 101
name: grasp_approaches
description: Detect, align, plan the grasp approach, pregrasp, grasp, retreat
args:
  enforce: true   # false: run the best-ranked plan even when a failure is predicted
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
          # an object cut off by the view: look again; the table's near edge out
          # of view (the coffee table): look down for it
          params: {recentre: true, find_edge: true}
    - skill: align
    - skill: plan_grasp
      params:
        approaches: [sideways, sideways_wall_tilted, sideways_wall, sideways_tilted, angled, top_down]   # in order of preference
        enforce: "{enforce}"
    - skill: pregrasp
    - skill: grasp
    - skill: retreat
    - skill: object_held
