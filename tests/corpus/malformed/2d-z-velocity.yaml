# A 2D model given a z velocity: its nodes would leave the plane.
# expect: error
# where: 24 boundary_conditions[0].velocity.z
# says: the model is 2D
# says: z component must be 0
# says: '5'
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
    velocity: {x: "1", z: 5}
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
