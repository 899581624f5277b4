# jh2 with the HEL below its pressure (sigma_HEL would be negative).
# expect: error
# where: 18 materials.alumina.classical.hugoniot_elastic_limit
# says: hugoniot_elastic_limit must exceed hel_pressure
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
    classical: {model: jh2, hugoniot_elastic_limit: 1.0e9, hel_pressure: 1.46e9, hydrostatic_tensile_strength: 0.262e9, intact_coefficient: 0.93, intact_exponent: 0.6, fractured_coefficient: 0.31, fractured_exponent: 0.6, fractured_strength_max: 0.2, damage_coefficient: 0.005, damage_exponent: 1}
    failure: {fracture_energy: 53.5}
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
