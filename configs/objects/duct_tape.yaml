# Roll of duct tape lying flat (objects.yaml duct_tape: estimate).
name: duct_tape
description: "Duct tape roll: ring 0.105 m outside, 0.076 m core, 0.048 m high, 0.25 kg (estimate)"
mass_kg: 0.25
rgba: [0.6, 0.62, 0.65, 1.0]
friction: [0.7, 0.01, 0.0001]      # tape cloth
shape:
  tube: {outer_diameter_m: 0.105, inner_diameter_m: 0.076, height_m: 0.048, segments: 12}
