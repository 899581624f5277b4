# Kalthoff-Winkler experiment as a 2D plane-stress model (the plate's 9 mm thickness as h):
# a maraging-steel plate, 100 mm in the direction of impact and 200 mm along the struck edge,
# has two parallel edge notches 50 mm long, 25 mm either side of the centre line (so 75 mm from
# the side edges). A steel projectile strikes the edge between the notches at 32 m/s; steel on
# steel of equal impedance gives the struck edge half that speed, so the nodes between the
# notches are driven at 16.5 m/s, as in Belytschko et al. (2003) and Borden et al. (2012).
# Cracks leave the notch tips at about 70 degrees to the notch and run to the side edges.
# PMB (plane stress, nu = 1/3), fracture energy from shared/REFERENCE.md. 1 mm spacing; for the
# 0.5, 0.25 and 0.125 mm runs change spacing to 0.5e-3, 0.25e-3 or 0.125e-3 and the impact
# zone's max x to 0.0015, 0.00075 or 0.000375 (three rows). Lengths in m.
title: Kalthoff-Winkler plate, 2D plane stress PMB, 1 mm spacing
discretization: {dimension: 2, thickness: 0.009, spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: plate, material: steel, shape: {rectangle: {min: [0, -0.05], max: [0.1, 0.15]}}}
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
  - {node_set: impact, velocity: [16.5, 0, 0]}
boundary_conditions:
  - {node_set: impact, velocity: {x: "16.5"}}
solver: {type: explicit, final_time: 1.2e-4, safety_factor: 0.8}
output:
  directory: out/kalthoff-winkler-2d
  fields: {every: 50}
  history: {every: 10}
