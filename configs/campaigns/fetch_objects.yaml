# Fetch beyond the campaign's objects (issue #18): configs/tasks/fetch.yaml in the
# kitchen as in fetch.yaml, with the six objects of fetch.yaml on five other seeds
# and six more objects of configs/objects (the pringles can, the cookies box, the
# coffee cup, the sponge, the shampoo bottle, the toy), 12 objects x 5 seeds. The
# appearance model knows all of them; no setting was tuned for the six more.
#
# How it differs from the paper: as fetch.yaml (no room, navigation or fetch task
# in the paper; Lucy's adaptive pick-up, not the paper's policy).
#
#   lucy campaign configs/campaigns/fetch_objects.yaml --out out/fetch_objects --workers 2
name: fetch_objects
task: tasks/fetch.yaml
args: {from: dining_table, to: counter}
scenes: [kitchen]
objects: [mug, cup, noodle_box, duct_tape, salt_box, stress_ball, pringles_can, cookies_box, coffee_cup, sponge, shampoo_bottle, toy]
seeds: [211, 212, 213, 214, 215]
max_sim_time_s: 300.0
