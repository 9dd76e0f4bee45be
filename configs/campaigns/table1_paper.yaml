# The paper's grasping experiment (Mitrevski et al., Table 1) with THE PAPER'S
# POLICY AS PUBLISHED (../shared/METHOD.md sections 2-4), as far as our simulation
# can run it: 15 objects x 2 surfaces x 10 trials = 300 trials.
#
# - primitive: ONE, recorded at the dining table and used on both surfaces
#   (configs/primitives/library_paper.yaml), learned as the paper's code did:
#   eq. 6 (Ijspeert: the forcing term scaled by g - y0), alpha_x = 1, 150 basis
#   functions with the authors' widths, per-basis locally weighted regression,
#   the demonstration resampled to 100 points;
# - pregrasps: the two hand-set ones, pregrasp_dining_table and
#   pregrasp_coffee_table, swung to directly (configs/tasks/grasp_paper.yaml);
# - grasp point: eq. 8, the visible points' centroid; fixed sideways orientation;
#   nothing retried (detection repeated until found, bounded);
# - placements: the paper says only that the pose varies and that some trials
#   need base motion; we use the same placements as table1_lucy.yaml (the same
#   seeds, the scene's region, the object file's yaw range), so the two
#   campaigns compare trial by trial.
#
# Still ours, not the paper's (the same in both campaigns): the simulated HSR and
# its sensing (depth noise, the safety stop from the wrist sensor, joint efforts
# and bumper), perception's segmentation, the alignment, the whole-body
# controller (its gains, its tracking check and timeouts), the retreat and the
# referee's 40 N strong-collision line.
#
#   lucy campaign configs/campaigns/table1_paper.yaml --out out/table1_paper --workers 2
name: table1_paper
task: tasks/grasp_paper.yaml
library: primitives/library_paper.yaml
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
