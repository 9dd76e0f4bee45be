# Cookies box (objects.yaml cookies_box: YCB 003_cracker_box, 0.060 x 0.158 x 0.210 m, 0.411 kg).
name: cookies_box
description: "Cookies box 0.06 x 0.158 x 0.21 m, 0.411 kg (YCB 003)"
mass_kg: 0.411
rgba: [0.75, 0.15, 0.15, 1.0]
friction: [0.6, 0.01, 0.0001]      # printed cardboard
shape:
  box: {size_m: [0.060, 0.158, 0.210]}
placement:
  yaw_deg: [75.0, 105.0]           # the 0.06 m thickness across the fingers
