# 500 g table-salt carton (objects.yaml salt_box: estimate; nearest YCB 004_sugar_box).
name: salt_box
description: "Salt carton 0.09 x 0.055 x 0.14 m, 0.52 kg (estimate)"
mass_kg: 0.52
rgba: [0.15, 0.35, 0.85, 1.0]
friction: [0.6, 0.01, 0.0001]      # printed cardboard
shape:
  box: {size_m: [0.09, 0.055, 0.14]}
placement:
  yaw_deg: [-20.0, 20.0]           # 0.055 m side across the fingers
