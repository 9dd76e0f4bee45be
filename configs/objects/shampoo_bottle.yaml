# 250-300 ml shampoo bottle, flattened oval as a box (objects.yaml shampoo_bottle: estimate).
name: shampoo_bottle
description: "Shampoo bottle 0.065 x 0.04 x 0.19 m, 0.28 kg (estimate)"
mass_kg: 0.28
rgba: [0.3, 0.8, 0.85, 1.0]
friction: [0.5, 0.01, 0.0001]      # glossy plastic
shape:
  box: {size_m: [0.065, 0.040, 0.190]}
placement:
  yaw_deg: [-20.0, 20.0]           # the 0.04 m side across the fingers
