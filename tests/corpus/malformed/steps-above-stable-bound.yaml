# final_time / steps above the stable time step.
# expect: error
# where: 27 solver.steps
# says: final_time / steps = 5e-05 s is
# says: times the stable time step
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
  final_time: 2.5e-4
  steps: 5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
