# A boundary condition naming a node set that does not exist: the error is at its node_set key.
# expect: error
# where: 22 boundary_conditions[0].node_set
# says: no node set named 'lefft'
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
  - velocity: {x: "1"}
    node_set: lefft
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
