# Emergency-stop button in a single-hole enclosure (objects.yaml e_stop: estimate):
# a 0.07 m square box 0.08 m high with the 0.04 m mushroom head 0.03 m proud, 0.11 m in all.
name: e_stop
description: "E-stop: enclosure 0.07 x 0.07 x 0.08 m + mushroom head 0.04 x 0.03 m, 0.25 kg (estimate)"
mass_kg: 0.25
rgba: [0.95, 0.8, 0.05, 1.0]
friction: [0.6, 0.01, 0.0001]      # plastic enclosure
shape:
  box: {size_m: [0.07, 0.07, 0.08]}
  extra_parts:
    - {type: cylinder, size_m: [0.04, 0.03], pos_m: [0.0, 0.0, 0.095]}
placement:
  yaw_deg: [-45.0, 45.0]
