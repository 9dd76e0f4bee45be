# Lucy primitive library (schema 1, docs/primitives.md): which primitive each skill
# uses, chosen by context. The first rule whose `when` holds is used; a rule
# without `when` always holds and comes last. Ranges are min <= value < max.
#
# Both primitives are learned from demonstrations recorded in simulation by
# tracking an ArUco board with the head camera (configs/demos/grasp_*.yaml ->
# grasp_*.csv -> sideways_grasp_*.yaml; docs/demonstrations.md). The synthetic
# stand-ins they replace (grasp_dining.yaml, grasp_coffee.yaml, learned from
# configs/demos/synthetic/) are no longer used here.
schema_version: 1

primitives:
  grasp_dining:
    file: sideways_grasp_dining.yaml
    description: >-
      Sideways grasp approach recorded at the dining table (top 0.74 m): forward,
      high over the edge, then down and level onto the object (concave).
      Demonstration: configs/demos/grasp_dining.yaml.
  grasp_coffee:
    file: sideways_grasp_coffee.yaml
    description: >-
      Sideways grasp approach for low surfaces such as the coffee table (top
      0.42 m): down early, then forward level onto the object (convex).
      Demonstration: configs/demos/grasp_coffee.yaml.
  grasp_top_down:
    file: top_down_grasp.yaml
    description: >-
      Top-down grasp approach recorded at the dining table with the palm down:
      forward high over the table, then down onto the point above the object.
      Serves both tables (the Hoffmann form keeps its shape for any start and
      goal). Used by the top_down and rim approaches (configs/approaches/).
      Demonstration: configs/demos/grasp_top_down.yaml.

skills:
  # The paper used one primitive per surface and a lower pregrasp for objects
  # below 0.5 m; here the surface class picks the primitive (low: below the robot
  # file's low_surface_below_m).
  grasp:
    - primitive: grasp_coffee
      when: {surface: low}
    - primitive: grasp_dining
  # Placing reuses the grasp approaches: the hand reaches the place point the
  # way it reached the object (one primitive, two skills).
  place:
    - primitive: grasp_coffee
      when: {surface: low}
    - primitive: grasp_dining
