# Pick-up with approaches and recoveries (issue #16): grasp_approaches.yaml (the
# approach chosen by context, failures predicted before moving) inside a recover
# node: when it fails, the recovery tree for the failure's reason runs
# (configs/tasks/recoveries/, docs/failures.md), at most three in all. Before
# success the robot keeps still 2 s watching the grip (hold_steady), so a grip
# that will not last is a slip it recovers from rather than a false success.
#
#   lucy run configs/tasks/grasp_adaptive.yaml --scene dining_table --object mug --seed 101
name: grasp_adaptive
description: Detect, align, plan the approach, grasp, retreat; recover by failure reason
success: held
root:
  include: recoveries/pick_with_recovery.yaml
