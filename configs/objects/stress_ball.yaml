# Foam stress ball, 2.5 in (objects.yaml stress_ball: estimate).
# Soft: its contacts give like a spring (docs/world.md, "Soft objects").
name: stress_ball
description: "Stress ball, diameter 0.063 m, 0.025 kg (estimate), soft"
mass_kg: 0.025
rgba: [0.1, 0.55, 0.9, 1.0]
friction: [0.9, 0.01, 0.002]       # foam: grippy, rolls poorly
condim: 6
shape:
  sphere: {diameter_m: 0.063}
# Reasoned estimate, not a measurement: a flat pad on a foam sphere is a Hertz
# contact, F = 4/3 E* sqrt(R) d^1.5. With R = 31.5 mm and soft PU foam of
# E ~ 50-100 kPa (nu ~ 0.3), the HSR's 10 N per finger sinks each pad 5.5-8.5 mm;
# the secant stiffness at 10 N for E = 70 kPa is ~1500 N/m. A sphere touches a pad
# at one point, so that is the contact stiffness: ~7 mm per side at 10 N (the
# opening shrinks from 63 to 48 mm; rigid: 58.5 mm), ~2 mm at 3 N.
softness:
  stiffness_N_per_m: 1500.0        # per contact point
  # Overdamped (foam does not bounce), and 1.5 rather than 1 because a contact's
  # friction shares its damping: at 1 a held object crept 6-8 mm over the 10 s
  # transport of test_grasp.py, at 1.5 3-4 mm (rigid objects: 2-3 mm).
  damping_ratio: 1.5
