# A 2D model given an initial z displacement (a list of 3).
# expect: error
# where: 26 initial_conditions[0].displacement
# says: the model is 2D
# says: '1e-6 * x'
discretization:
  dimension: 2
  thickness: 1.0e-3
  spacing: 1.0e-3
blocks:
  - name: plate
    material: steel
    shape: {rectangle: {min: [0, 0], max: [0.01, 0.01]}}
materials:
  steel:
    model: pmb
    density: 8000
    youngs_modulus: 191.0e9
node_sets:
  left: {block: plate, rectangle: {min: [0, 0], max: [0.001, 0.01]}}
boundary_conditions:
  - node_set: left
    velocity: {x: "1"}
initial_conditions:
  - block: plate
    displacement: [0, 0, "1e-6 * x"]
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
