# A contact pair's own friction coefficient below 0.
# expect: error
# where: 30 contact.pairs[0].friction
# says: expected a friction coefficient >= 0, got -0.5
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    shape: {box: {min: [0, 0, 0], max: [0.01, 0.01, 0.002]}}
  - name: puck
    material: steel
    shape: {box: {min: [0.003, 0.003, 0.005], max: [0.006, 0.006, 0.008]}}
materials:
  steel:
    model: pmb
    density: 8000
    youngs_modulus: 191.0e9
    failure: {critical_stretch: 0.01}
node_sets:
  left: {block: plate, box: {min: [0, 0, 0], max: [0.001, 0.01, 0.002]}}
boundary_conditions:
  - node_set: left
    velocity: {x: "1"}
contact:
  radius: 4.0e-4
  spring_constant: 1.0e10
  pairs:
    - {blocks: [plate, puck], friction: -0.5}
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
