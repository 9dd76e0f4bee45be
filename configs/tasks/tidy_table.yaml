# Tidy a table (issue #18): move every object from one surface to another. The
# base drives to the surface to clear; then, until the head sees nothing left on
# it: the nearest object is picked up (the adaptive pick-up with its recoveries),
# carried to the other surface, set down on a free place there, and the base
# drives back. `max_objects` bounds the loop (one more round than objects: the
# last round looks and finds the surface clear). The referee judges `tidied`:
# every object that stood on `from` stands upright on `to`, and the base touched
# nothing.
#
#   lucy run configs/tasks/tidy_table.yaml --scene living_room --object mug --seed 1
name: tidy_table
description: Move every object from one surface to another, nearest first
args:
  from: coffee_table
  to: side_table
  max_objects: 4           # rounds of the loop: objects to move, plus one
success: {tidied: {from: "{from}", to: "{to}"}}
root:
  sequence: tidy_table
  memory: true
  children:
    - skill: move_to
      name: go_to_table
      params: {place: "{from}"}
    - repeat: {times: "{max_objects}"}
      name: each_object
      child:
        selector: one_object
        memory: true
        children:
          - sequence: move_one
            memory: true
            children:
              - skill: detect
                name: find_nearest
                params: {choose: nearest, recentre: true, find_edge: true}
              - include: recoveries/pick_with_recovery.yaml
              - skill: move_to
                name: carry
                params: {place: "{to}"}
              - include: recoveries/put_down_on.yaml
              - skill: move_to
                name: back_to_table
                params: {place: "{from}"}
          # the look found nothing on the surface: it is clear (this round
          # succeeds and the next ones look again); a failure anywhere else
          # fails the tidy-up
          - failed_with: [not_detected]
            node: find_nearest
            name: table_clear
