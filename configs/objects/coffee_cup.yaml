# Disposable to-go coffee cup, 12 oz (objects.yaml coffee_cup: estimate).
name: coffee_cup
description: "Paper coffee cup: rim 0.09 m, base 0.06 m, 0.11 m high, 0.02 kg (estimate)"
mass_kg: 0.02
rgba: [0.95, 0.93, 0.88, 1.0]
friction: [0.6, 0.01, 0.0001]      # coated paper
shape:
  cup: {rim_diameter_m: 0.09, base_diameter_m: 0.06, height_m: 0.11, wall_thickness_m: 0.003, segments: 12}
