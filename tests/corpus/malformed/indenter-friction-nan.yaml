# An indenter whose friction coefficient is not a number.
# expect: error
# where: 25 indenters[0].friction
# says: expected a number, got '.nan'
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    shape: {box: {min: [0, 0, 0], max: [0.01, 0.01, 0.002]}}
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
indenters:
  - {name: tip, center: [0.005, 0.005, 0.003], radius: 0.001, stiffness: 1.0e18,
     friction: .nan}
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
