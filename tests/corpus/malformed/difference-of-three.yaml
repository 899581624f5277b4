# A difference of three shapes: it takes exactly two.
# expect: error
# where: 13 blocks[0].shape.difference
# says: difference takes exactly two shapes [A, B] (A minus B), got 3
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    shape:
      difference:
        - box: {min: [0, 0, 0], max: [0.01, 0.01, 0.002]}
        - sphere: {center: [0.005, 0.005, 0.001], radius: 0.002}
        - sphere: {center: [0.002, 0.002, 0.001], radius: 0.001}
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
