# Kitchen sponge (objects.yaml sponge: YCB 026_sponge, 0.072 x 0.114 x 0.014 m, 0.0062 kg).
# Soft: its contacts give like a spring (docs/world.md, "Soft objects").
name: sponge
description: "Sponge 0.072 x 0.114 x 0.014 m, 0.0062 kg (YCB 026), soft"
mass_kg: 0.0062
rgba: [0.95, 0.85, 0.2, 1.0]
friction: [1.0, 0.01, 0.0001]      # foam
shape:
  box: {size_m: [0.072, 0.114, 0.014]}
placement:
  yaw_deg: [70.0, 110.0]           # the 0.072 m side across the fingers
# Reasoned estimate, not a measurement. A finger pad meets the sponge's 14 mm high
# side on a 40 x 14 mm patch, which MuJoCo's box-box contact makes 4 points (6-8 at
# the deeper end). Foam of E ~ 30-60 kPa, 36 mm of it to the middle, gives
# E A / L ~ 450-900 N/m per side: 110-230 N/m per point, 3 N sinking a pad 3-7 mm.
# 500 N/m per point is stiffer than that on purpose: a pad (10 mm thick) sunk
# deeper than ~9 mm passes through the box (300 N/m did at 15 N per finger), and
# 500 keeps that beyond twice the HSR's 10 N grip (measured: 20 N holds, 25 N
# passes). At 500: ~1.5 mm per side at 3 N, ~5 mm at 10 N (the opening shrinks
# from 72 to 62 mm; rigid: 68 mm); tests/world/test_soft_objects.py checks it.
softness:
  stiffness_N_per_m: 500.0         # per contact point
  # Overdamped (foam does not bounce), and 1.5 rather than 1 because a contact's
  # friction shares its damping: at 1 a held object crept 6-8 mm over the 10 s
  # transport of test_grasp.py, at 1.5 3-4 mm (rigid objects: 2-3 mm).
  damping_ratio: 1.5
