# Foam stress ball, 2.5 in (objects.yaml stress_ball: estimate).
name: stress_ball
description: "Stress ball, diameter 0.063 m, 0.025 kg (estimate)"
mass_kg: 0.025
rgba: [0.1, 0.55, 0.9, 1.0]
friction: [0.9, 0.01, 0.002]       # foam: grippy, rolls poorly
condim: 6
shape:
  sphere: {diameter_m: 0.063}
