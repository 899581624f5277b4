# A 2D model given a z body force.
# expect: error
# where: 22 boundary_conditions[0].body_force.z
# says: z component must be 0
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
    body_force: {z: "1e9"}
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
