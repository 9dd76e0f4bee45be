# Pringles can (objects.yaml pringles_can: YCB 001_chips_can, 0.075 x 0.25 m, 0.205 kg).
name: pringles_can
description: "Pringles can, diameter 0.075 m, 0.25 m high, 0.205 kg (YCB 001)"
mass_kg: 0.205
rgba: [0.85, 0.1, 0.1, 1.0]
friction: [0.6, 0.01, 0.0001]      # paper label
shape:
  cylinder: {diameter_m: 0.075, height_m: 0.25}
