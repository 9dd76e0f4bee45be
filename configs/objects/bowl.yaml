# Bowl (objects.yaml bowl: YCB 024_bowl, rim 0.159 m, ~0.098 m at the foot, 0.053 m high, 0.147 kg).
# Wider than the 0.137 m gripper opening.
name: bowl
description: "Bowl: rim 0.159 m, foot 0.098 m, 0.053 m high, 0.147 kg (YCB 024)"
mass_kg: 0.147
rgba: [0.95, 0.95, 0.97, 1.0]
friction: [0.5, 0.01, 0.0001]      # glazed surface
shape:
  bowl: {rim_diameter_m: 0.159, base_diameter_m: 0.098, height_m: 0.053, wall_thickness_m: 0.005, segments: 12}
