# Recovery from a collision (a safety stop; the server has already eased off):
# withdraw, detect again, and plan with more clearance (2 cm to the table, 1 cm to
# the object) so the approach that hit, and any that pass as close, is not chosen.
name: collision
description: Withdraw, detect again, grasp with an approach with more clearance
success: held
root:
  include: pick_again.yaml
  name: regrasp_clear
  args: {table_margin_m: 0.02, object_margin_m: 0.01, back_m: 0.30}
