# A time_step 1000 times the stable one: the run would diverge (it used to run to
# "complete" with every energy NaN).
# expect: error
# where: 28 solver.time_step
# says: time_step 5e-05 s is
# says: times the stable time step
# says: allow_unstable_time_step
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
  time_step: 5.0e-5
  steps: 5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
