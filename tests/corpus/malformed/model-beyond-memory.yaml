# A 1 m cube at 1 mm with a horizon of 10 spacings: 1e9 nodes, 4e12 bonds, tens of TiB.
# expect: error
# where: 7 discretization.spacing
# says: the model would need about
# says: more than the
discretization:
  spacing: 1.0e-3
  horizon_factor: 10
blocks:
  - name: plate
    material: steel
    shape: {box: {min: [0, 0, 0], max: [1, 1, 1]}}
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
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
