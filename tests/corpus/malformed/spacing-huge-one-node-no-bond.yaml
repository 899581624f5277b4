# A spacing larger than the body: one node, no bond; not 'the horizon is smaller than the spacing'.
# expect: error
# where: 7 discretization.spacing
# says: block 'plate' has a single node
# says: larger than its shape
discretization:
  spacing: 1.0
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
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
