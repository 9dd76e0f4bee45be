# Fetch (issue #18): bring the named object from one surface of the room to
# another. The base drives to the surface it stands on (move_to: a path on the
# room map, around the furniture, the base laser watching the way), the head
# finds the object among the others there by its appearance (detect with
# `object`), the pick-up is the adaptive one with its recoveries
# (recoveries/pick_with_recovery.yaml), the base carries it to the other surface
# and the object is set down on a free place there (recoveries/put_down_on.yaml).
# The referee judges `fetched`: the object stands upright on `to`, and the base
# touched nothing on the way.
#
#   lucy run configs/tasks/fetch.yaml --scene kitchen --object mug --seed 1
name: fetch
description: Bring the named object from one surface to another
args:
  object: mug              # the object id (configs/objects) to bring; a trial's object unless set
  from: dining_table       # the surface (a place of the room) it stands on
  to: counter              # the surface to put it on
success: {fetched: {to: "{to}"}}
root:
  sequence: fetch
  memory: true
  children:
    - skill: move_to
      name: go_to_object
      params: {place: "{from}"}
    - timeout: {duration_s: 30.0}
      name: find_object
      child:
        retry: {attempts: 3}
        child:
          skill: detect
          name: find_by_name
          params: {object: "{object}", recentre: true, find_edge: true}
    - include: recoveries/pick_with_recovery.yaml
    - skill: move_to
      name: carry
      params: {place: "{to}"}
    - include: recoveries/put_down_on.yaml
