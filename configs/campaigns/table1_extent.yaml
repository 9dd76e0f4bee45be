# Table 1 again with one change to Lucy's baseline (table1_lucy.yaml): the grasp point is the centre of
# the box fitted to the object's visible points (perception's extent correction)
# instead of the mean of the visible points (eq. 8), which lies about 2 cm towards
# the camera and 1.3 cm up (docs/perception.md). Same seeds, so the two campaigns
# compare trial by trial.
#
# Everything else is table1_lucy.yaml (Lucy's baseline, not the paper's policy:
# see that file and docs/campaigns.md), with the same placements: each trial's
# seed places the object in the scene's placement region at a yaw from the
# object's file.
#
#   lucy campaign configs/campaigns/table1_extent.yaml --out out/table1_extent --workers 2
name: table1_extent
task: tasks/grasp.yaml
args: {correction: extent}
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
