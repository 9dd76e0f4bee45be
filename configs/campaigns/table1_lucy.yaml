# The paper's grasping experiment (Mitrevski et al., Table 1) run with LUCY'S
# BASELINE POLICY, not the paper's (that is table1_paper.yaml): 15 objects x 2
# surfaces x 10 trials = 300 trials of configs/tasks/grasp.yaml (detect, align,
# pregrasp, grasp with whole-body motion, retreat; sideways grasp, fixed
# orientation, the grasp point from eq. 8's visible centroid, no recovery).
#
# How it differs from the paper's policy (docs/campaigns.md):
# - primitives: the Hoffmann formulation (the shape kept for any start and goal),
#   alpha_x = ln 100, 50 basis functions, ridge regression; two primitives, one
#   recorded at each table, chosen by the detected surface height
#   (configs/primitives/library.yaml);
# - pregrasps: pregrasp_high / pregrasp_low, found with the whole-body server's
#   reach check, the low one reached through pregrasp_low_via; the paper's were
#   set by hand (pregrasp_dining_table / pregrasp_coffee_table);
# - placements: the same as table1_paper.yaml: each trial's seed places the object
#   in the scene's placement region (configs/scenes/*.yaml `placement`: 0.06-0.30 m
#   from the dining table's edge, 0.06-0.35 m from the coffee table's, +-0.25 m
#   sideways) at a yaw from the object's file (`placement.yaw_deg`): the noodle,
#   salt box, shampoo and toy within 15-20 deg of facing the robot, the cookies
#   box and the sponge turned 70-110 deg to show their narrow side, the e-stop
#   within 45 deg, round objects at any yaw. After alignment the base stays at least 0.40 m from the
#   edge, so about a third of the trials need whole-body motion, as in the paper.
#   The same ten seeds are used in every cell.
#
#   lucy campaign configs/campaigns/table1_lucy.yaml --out out/table1_lucy --workers 2
name: table1_lucy
task: tasks/grasp.yaml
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
