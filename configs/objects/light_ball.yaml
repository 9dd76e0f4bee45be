# Light toy ball of tennis-ball size (objects.yaml light_ball: estimate; YCB 056_tennis_ball geometry).
name: light_ball
description: "Light ball, diameter 0.065 m, 0.04 kg (estimate)"
mass_kg: 0.04
rgba: [0.85, 0.9, 0.15, 1.0]
friction: [0.8, 0.01, 0.001]       # rubbery felt; rolling resistance keeps it from rolling off
condim: 6
shape:
  sphere: {diameter_m: 0.065}
