# Plastic drinking cup (objects.yaml cup: YCB 065-f_cups, rim 0.080, height 0.070, 0.026 kg).
# The base diameter is our estimate (the YCB stacking cups taper).
name: cup
description: "Plastic cup: rim 0.08 m, base 0.065 m (estimate), 0.07 m high, 0.026 kg (YCB 065-f)"
mass_kg: 0.026
rgba: [0.2, 0.75, 0.35, 1.0]
friction: [0.5, 0.01, 0.0001]      # smooth plastic
shape:
  cup: {rim_diameter_m: 0.08, base_diameter_m: 0.065, height_m: 0.07, wall_thickness_m: 0.003, segments: 12}
