# A polygon with two points.
# expect: error
# where: 12 blocks[0].shape.polygon.points
# says: expected a list of at least 3 points [[x, y], ...]
discretization:
  dimension: 2
  thickness: 1.0e-3
  spacing: 1.0e-3
blocks:
  - name: plate
    material: steel
    shape: {polygon: {points: [[0, 0], [0.01, 0.01]]}}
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
