# A JH-2 key given to drucker_prager.
# expect: error
# where: 18 materials.alumina.classical.hel_pressure
# says: hel_pressure applies to classical model jh2, not drucker_prager
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: tile
    material: alumina
    shape: {box: {min: [0, 0, 0], max: [0.008, 0.008, 0.008]}}
materials:
  alumina:
    model: correspondence
    density: 3900
    bulk_modulus: 220.0e9
    shear_modulus: 152.0e9
    classical: {model: drucker_prager, compressive_strength: 2.0e9, friction_angle: 30, hel_pressure: 1.46e9}
    failure: {fracture_energy: 53.5}
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
