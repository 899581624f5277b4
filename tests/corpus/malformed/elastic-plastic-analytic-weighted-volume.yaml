# The analytic weighted volume in an elastic_plastic block: its force states are the gradient of its
# energy with the lattice sum only (LPS has the surface term the analytic m needs).
# expect: error
# where: 22 materials.steel.weighted_volume
# says: weighted_volume 'analytic' is implemented for model 'lps' only, not 'elastic_plastic'
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    shape: {box: {min: [0, 0, 0], max: [0.01, 0.01, 0.002]}}
materials:
  steel:
    model: elastic_plastic
    density: 8000
    youngs_modulus: 191.0e9
    poissons_ratio: 0.3
    yield_stress: 3.0e8
    hardening_modulus: 0
    failure: {critical_stretch: 0.01}
    weighted_volume: analytic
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
