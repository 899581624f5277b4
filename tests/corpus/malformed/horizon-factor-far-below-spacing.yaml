# horizon_factor 0.003015, a typo for horizon: no bonds, and a search grid of cells 1000 times too fine (std::bad_alloc before).
# expect: error
# where: 9 discretization.horizon_factor
# says: 0.00301 times its spacing
# says: no node would have a bond
# says: meant as 'horizon: 0.003015'
discretization:
  spacing: 1.0e-3
  horizon_factor: 0.003015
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
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
