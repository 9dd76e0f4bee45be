# Table 1 with the grasp approach chosen by context (issue #15): the same objects,
# surfaces and seeds as table1_lucy.yaml (Lucy's baseline, not the paper's policy),
# run with configs/tasks/grasp_approaches.yaml: after alignment plan_grasp plans the
# sideways, sideways_wall, angled and top-down approaches that apply to what was
# seen, checks each before moving (kinematics along the path, the sweep of the
# robot's collision geoms against the perceived table and object) and runs the
# first feasible one; a
# predicted failure ends the trial before the arm moves. No recovery.
#
# How it differs from the paper: as table1_lucy.yaml (docs/campaigns.md), plus the
# approaches and planning, which the paper names as future work.
#
#   lucy campaign configs/campaigns/table1_approaches.yaml --out out/table1_approaches --workers 2
name: table1_approaches
task: tasks/grasp_approaches.yaml
scenes: [dining_table, coffee_table]
objects:
  - noodle_box
  - salt_box
  - light_ball
  - duct_tape
  - coffee_cup
  - cup
  - mug
  - toy
  - e_stop
  - sponge
  - bowl
  - stress_ball
  - cookies_box
  - shampoo_bottle
  - pringles_can
seeds: [101, 102, 103, 104, 105, 106, 107, 108, 109, 110]
max_sim_time_s: 120.0
reference_label: paper
reference_trials: 10
# Table 1 of the paper: successful grasps out of 10 (../shared/METHOD.md).
reference:
  noodle_box: {dining_table: 5, coffee_table: 9}
  salt_box: {dining_table: 10, coffee_table: 4}
  light_ball: {dining_table: 10, coffee_table: 0}
  duct_tape: {dining_table: 9, coffee_table: 10}
  coffee_cup: {dining_table: 9, coffee_table: 10}
  cup: {dining_table: 9, coffee_table: 10}
  mug: {dining_table: 7, coffee_table: 10}
  toy: {dining_table: 8, coffee_table: 7}
  e_stop: {dining_table: 4, coffee_table: 0}
  sponge: {dining_table: 10, coffee_table: 9}
  bowl: {dining_table: 7, coffee_table: 9}
  stress_ball: {dining_table: 10, coffee_table: 10}
  cookies_box: {dining_table: 8, coffee_table: 10}
  shampoo_bottle: {dining_table: 10, coffee_table: 8}
  pringles_can: {dining_table: 6, coffee_table: 9}
