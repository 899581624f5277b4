# friedlander with t_d = 0: NaN, refused as a non-finite value.
# expect: error
# where: 22 boundary_conditions[0].pressure
# says: gives NaN
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    shape: {box: {min: [0, 0, 0], max: [0.01, 0.01, 0.004]}}
materials:
  steel:
    model: pmb
    density: 8000
    youngs_modulus: 191.0e9
node_sets:
  inside: {block: plate, box: {min: [0.004, 0.004, 0.0015], max: [0.006, 0.006, 0.0025]}}
  top: {block: plate, box: {min: [0, 0, 0.003], max: [0.01, 0.01, 0.004]}}
boundary_conditions:
  - node_set: top
    pressure: "friedlander(t, 1e6, 0, 1)"
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
