# Dust above a damage of 1, which no node reaches.
# expect: error
# where: 31 output.fragments.max_damage
# says: expected a damage in (0, 1]
discretization:
  dimension: 2
  thickness: 1.0e-3
  spacing: 1.0e-3
blocks:
  - name: plate
    material: steel
    shape: {annulus: {center: [0.005, 0.005], radius: 0.004, inner_radius: 0.002}}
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
  fragments: {every: 5, max_damage: 1.5}
