# Table 1 with approaches and recoveries (issue #16): the same objects, surfaces
# and seeds as table1_lucy.yaml (Lucy's baseline, not the paper's policy) and
# table1_approaches.yaml, run with configs/tasks/grasp_adaptive.yaml: the approach
# chosen by context as in table1_approaches, and when the pick-up fails the
# recovery tree for the failure's reason runs (configs/tasks/recoveries/, at most
# three recoveries); before success the robot holds still 2 s watching the grip.
# The budget is 300 s of sim time (120 s in the other Table 1 campaigns), for the
# recoveries.
#
# How it differs from the paper: as table1_approaches.yaml (docs/campaigns.md),
# plus recovery by failure reason, which the paper does not have (its protocol
# repeats only detection).
#
#   lucy campaign configs/campaigns/table1_recovery.yaml --out out/table1_recovery --workers 2
name: table1_recovery
task: tasks/grasp_adaptive.yaml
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
max_sim_time_s: 300.0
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
