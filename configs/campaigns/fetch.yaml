# Fetch (issue #18): bring the trial's object from the dining table to the counter
# in the kitchen (configs/scenes/kitchen.yaml), with configs/tasks/fetch.yaml: the
# base drives from the door to the dining table, the head finds the object by its
# appearance among the clutter there (a cup and a noodle box, each left out when it
# is the trial's object), the adaptive pick-up with its recoveries, the drive to the
# counter (a salt box already stands there), a free place on it. The referee judges
# `fetched`: the object stands upright on the counter and the base touched nothing.
# 6 objects x 10 seeds; the placements (the object, the clutter) come from the seed.
#
# How it differs from the paper: the paper has no room, no navigation and no fetch
# task; the pick-up is Lucy's adaptive one (table1_approaches.yaml,
# docs/campaigns.md), not the paper's policy.
#
#   lucy campaign configs/campaigns/fetch.yaml --out out/fetch --workers 2
name: fetch
task: tasks/fetch.yaml
args: {from: dining_table, to: counter}
scenes: [kitchen]
objects: [mug, cup, noodle_box, duct_tape, salt_box, stress_ball]
seeds: [201, 202, 203, 204, 205, 206, 207, 208, 209, 210]
max_sim_time_s: 300.0
