# The approaches campaign with the prediction recorded but not enforced: plan_grasp
# still plans and ranks every approach before moving, but runs the best-ranked plan
# even when it predicts a failure, so the prediction can be measured against what
# happened (the report's precision and recall). Otherwise table1_approaches.yaml.
#
#   lucy campaign configs/campaigns/table1_predict.yaml --out out/table1_predict --workers 2
name: table1_predict
task: tasks/grasp_approaches.yaml
args: {enforce: false}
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
