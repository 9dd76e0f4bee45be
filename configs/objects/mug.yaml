# Mug (objects.yaml mug: YCB 025_mug, body 0.080 x 0.082 m, 0.116 m with handle, 0.118 kg).
name: mug
description: "Mug: body 0.08 m across, 0.082 m high, handle 0.036 m out, 0.118 kg (YCB 025)"
mass_kg: 0.118
rgba: [0.8, 0.12, 0.1, 1.0]
friction: [0.5, 0.01, 0.0001]      # glazed surface
shape:
  mug: {body_diameter_m: 0.080, height_m: 0.082, handle_width_m: 0.036, handle_height_m: 0.06, wall_thickness_m: 0.005, segments: 12}
