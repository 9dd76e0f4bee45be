# Kitchen sponge (objects.yaml sponge: YCB 026_sponge, 0.072 x 0.114 x 0.014 m, 0.0062 kg).
# Rigid here; the real sponge is soft (see docs/world.md).
name: sponge
description: "Sponge 0.072 x 0.114 x 0.014 m, 0.0062 kg (YCB 026)"
mass_kg: 0.0062
rgba: [0.95, 0.85, 0.2, 1.0]
friction: [1.0, 0.01, 0.0001]      # foam
shape:
  box: {size_m: [0.072, 0.114, 0.014]}
placement:
  yaw_deg: [70.0, 110.0]           # the 0.072 m side across the fingers
