# Recovery from a slip (the object left the gripper after the grasp closed): when
# both fingers still press on something, hold still 2 s more and see; else the
# object fell back onto the table or beside it. Withdraw (lifting 8 cm), look
# again at the table, detect it, and grasp it with the next approach at its box
# centre. An object that fell off the table (to the floor, or onto the robot's
# base) is not taken: detect refuses an object on another surface than the one it
# was found on (same_surface_m), and the recovery ends not_detected
# (docs/failures.md). Picking it up from the floor was tried and left out: the
# object lies by the table's foot, the arm going down meets the table top, which
# the planner does not know as an obstacle when the floor is the surface.
name: slip
description: Withdraw, look where the object fell, grasp again with the next approach
success: held
root:
  selector: regrasp_fallen
  memory: true
  children:
    # First, is it gone? The opening narrows as a grip re-seats (the coffee
    # table's mug, seed 101, 18 mm as its handle left the palm, still held): with
    # both fingers still pressing, 2 s more of holding still decide, the opening
    # now measured from where it is (the narrowing since the grip settled is what
    # failed). A grip still sliding out narrows on, and the pick-up below runs.
    - sequence: still_in_hand
      memory: true
      children:
        - skill: object_held
          name: fingers_still_press
          params: {max_closing_m: 0.137}
        - skill: hold_steady
          name: held_after_all
          params: {max_closing_m: 0.137}
    - include: pick_again.yaml
      name: pick_fallen
      args: {correction: extent, lift_m: 0.08}
