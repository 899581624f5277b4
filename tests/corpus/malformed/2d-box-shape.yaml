# A 3D box in a 2D model.
# expect: error
# where: 12 blocks[0].shape.box
# says: 'box' is a 3D shape but the model is 2D (discretization.dimension)
discretization:
  dimension: 2
  thickness: 1.0e-3
  spacing: 1.0e-3
blocks:
  - name: plate
    material: steel
    shape: {box: {min: [0, 0, 0], max: [0.01, 0.01, 0.001]}}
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
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
