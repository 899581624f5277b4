# A run of 1e12 steps with fields every 10 steps: check estimates the wall time and the output, and warns that it will not fit.
# expect: warning
# where: 31 output.fields.every
# says: estimate: wall time about
# says: more than the
# says: free on the disk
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
  time_step: 1.0e-8
  final_time: 1.0e4
output:
  directory: out-corpus
  fields: {every: 10}
  history: {every: 1}
