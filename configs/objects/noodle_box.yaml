# Instant-noodle pack (objects.yaml noodle_box: estimate, no YCB analogue).
name: noodle_box
description: "Instant-noodle box 0.13 x 0.10 x 0.07 m, 0.09 kg (estimate)"
mass_kg: 0.09
rgba: [0.95, 0.55, 0.1, 1.0]
friction: [0.6, 0.01, 0.0001]      # printed cardboard
shape:
  box: {size_m: [0.13, 0.10, 0.07]}
placement:
  yaw_deg: [-15.0, 15.0]           # set down facing the robot; 0.10 m side across the fingers
