# Lucy primitive library (schema 1, docs/primitives.md): which primitive each skill
# uses, chosen by context. The first rule whose `when` holds is used; a rule
# without `when` always holds and comes last. Ranges are min <= value < max.
#
# Both primitives are learned from SYNTHETIC stand-in demonstrations
# (configs/demos/synthetic/, see their provenance) until real ones are recorded.
schema_version: 1

primitives:
  grasp_dining:
    file: grasp_dining.yaml
    description: >-
      Sideways grasp approach recorded at the dining table (top 0.74 m): forward,
      high over the edge, then slightly down and level (concave).
  grasp_coffee:
    file: grasp_coffee.yaml
    description: >-
      Sideways grasp approach for low surfaces such as the coffee table (top
      0.42 m): down early, then forward level (convex).

skills:
  # The paper used one primitive per surface and a lower pregrasp for objects
  # below 0.5 m; here the surface height picks the primitive.
  grasp:
    - primitive: grasp_coffee
      when: {surface_height_m: {max: 0.55}}
    - primitive: grasp_dining
  # Placing reuses the grasp approaches: the hand reaches the place point the
  # way it reached the object (one primitive, two skills).
  place:
    - primitive: grasp_coffee
      when: {surface_height_m: {max: 0.55}}
    - primitive: grasp_dining
