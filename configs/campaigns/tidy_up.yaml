# Tidy-up (issue #18): clear the coffee table of the living room
# (configs/scenes/living_room.yaml) onto the long side table, with
# configs/tasks/tidy_table.yaml: the base drives from the door to the coffee
# table; until the head sees nothing left there, the nearest object is picked up
# (the adaptive pick-up with its recoveries), carried to the side table, set down
# on a free place there, and the base drives back. Three objects each trial (the
# mug, the noodle box and the cup: the trial's object is placed by the scene's
# `placement`, the other two by its `objects`), placed from the seed. The referee
# judges `tidied`: all three stand upright on the side table, and the base touched
# nothing. 3 x 10 trials.
#
# How it differs from the paper: the paper has no room, no navigation and no
# tidy-up task; the pick-up is Lucy's adaptive one, not the paper's policy.
#
#   lucy campaign configs/campaigns/tidy_up.yaml --out out/tidy_up --workers 2
name: tidy_up
task: tasks/tidy_table.yaml
args: {from: coffee_table, to: side_table, max_objects: 4}
scenes: [living_room]
objects: [mug, noodle_box, cup]
seeds: [301, 302, 303, 304, 305, 306, 307, 308, 309, 310]
max_sim_time_s: 600.0
