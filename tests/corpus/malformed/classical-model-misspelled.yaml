# A correspondence material whose classical model is misspelled.
# expect: error
# where: 19 materials.steel.classical.model
# says: expected one of 'linear_elastic', 'j2_plastic', 'drucker_prager', 'jh2', got 'j2_plasticity'
# says: did you mean 'j2_plastic'?
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    shape: {box: {min: [0, 0, 0], max: [0.01, 0.01, 0.002]}}
materials:
  steel:
    model: correspondence
    density: 8000
    youngs_modulus: 191.0e9
    poissons_ratio: 0.3
    classical: {model: j2_plasticity, yield_stress: 4.0e8}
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
