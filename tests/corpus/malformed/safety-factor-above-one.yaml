# A safety factor above 1.
# expect: error
# where: 26 solver.safety_factor
# says: expected a value in (0, 1], got 1.5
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
solver:
  type: explicit
  final_time: 5.0e-8
  safety_factor: 1.5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
