# Kalthoff-Winkler experiment as a 2D plane-stress model (the plate's 9 mm thickness as h):
# a maraging-steel plate with two parallel edge notches is struck between the notches at
# 32 m/s; cracks leave the notch tips at about 70 degrees to the notch. PMB (plane stress,
# nu = 1/3), fracture energy from shared/REFERENCE.md. 1 mm spacing; for the 0.5 mm and
# 0.25 mm runs change spacing to 0.5e-3 or 0.25e-3 and the impact zone's max x to 0.0015 or
# 0.00075 (three rows). Lengths in m.
title: Kalthoff-Winkler plate, 2D plane stress PMB, 1 mm spacing
discretization: {dimension: 2, thickness: 0.009, spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: plate, material: steel, shape: {rectangle: {min: [0, 0], max: [0.2, 0.1]}}}
materials:
  steel:
    model: pmb
    density: 8000
    youngs_modulus: 191.0e9
    failure: {fracture_energy: 22170}
precracks:   # the two notches, 50 mm long, 25 mm either side of the centre line
  - segment: {start: [-0.001, 0.025], end: [0.05, 0.025]}
  - segment: {start: [-0.001, 0.075], end: [0.05, 0.075]}
node_sets:
  impact: {rectangle: {min: [-1, 0.025], max: [0.003, 0.075]}}
initial_conditions:
  - {node_set: impact, velocity: [32, 0, 0]}
boundary_conditions:
  - {node_set: impact, velocity: {x: "32"}}
solver: {type: explicit, final_time: 9.0e-5, safety_factor: 0.8}
output:
  directory: out/kalthoff-winkler-2d
  fields: {every: 50}
  history: {every: 10}
