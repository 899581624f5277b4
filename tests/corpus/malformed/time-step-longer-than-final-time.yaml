# A time_step above final_time.
# expect: error
# where: 25 solver.time_step
# says: time_step 0.001 s is more than 10 times final_time 1e-05 s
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
  time_step: 1.0e-3
  final_time: 1.0e-5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
