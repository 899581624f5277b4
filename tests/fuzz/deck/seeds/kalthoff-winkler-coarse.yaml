# Kalthoff-Winkler experiment: a maraging-steel plate, 100 mm in the direction of impact and
# 200 mm along the struck edge, with two parallel edge notches 50 mm long, 25 mm either side of
# the centre line (75 mm from the side edges). A steel projectile strikes the edge between the
# notches at 32 m/s, which drives it at half that speed (equal impedance): the nodes between the
# notches move at 16.5 m/s. Cracks leave the notch tips at about 70 degrees to the notch.
# PMB (bond-based, nu = 1/4), fracture energy from shared/REFERENCE.md. Lengths in m.
title: Kalthoff-Winkler plate, PMB, 2 mm spacing (coarse)
discretization: {spacing: 2.0e-3, horizon_factor: 3.015}
blocks:
  - name: plate
    material: steel
    shape: {box: {min: [0, -0.05, 0], max: [0.1, 0.15, 0.01]}}
materials:
  steel:
    model: pmb
    density: 8000
    youngs_modulus: 191.0e9
    failure: {fracture_energy: 22170}
precracks:   # the two notches, 50 mm long, 25 mm either side of the centre line
  - {rectangle: {corner: [0, 0.025, -1], edge1: [0.05, 0, 0], edge2: [0, 0, 3]}}
  - {rectangle: {corner: [0, 0.075, -1], edge1: [0.05, 0, 0], edge2: [0, 0, 3]}}
node_sets:
  impact: {block: plate, box: {min: [0, 0.025, 0], max: [0.004, 0.075, 0.01]}}
initial_conditions:
  - {node_set: impact, velocity: [16.5, 0, 0]}
boundary_conditions:
  - {node_set: impact, velocity: {x: "16.5"}}
solver: {type: explicit, final_time: 1.2e-4, safety_factor: 0.8}
output:
  directory: out/kalthoff-winkler-coarse
  fields: {every: 50}
  history: {every: 10}
