# Hand-sized toy (objects.yaml toy: estimate, bounding box).
name: toy
description: "Toy, bounding box 0.07 x 0.05 x 0.10 m, 0.06 kg (estimate)"
mass_kg: 0.06
rgba: [0.65, 0.2, 0.75, 1.0]
friction: [0.6, 0.01, 0.0001]      # plastic
shape:
  box: {size_m: [0.07, 0.05, 0.10]}
placement:
  yaw_deg: [-20.0, 20.0]
