# An output format that Peridot does not write.
# expect: error
# where: 25 output.format
# requires: exodus
# says: expected vtu or exodus, got 'netcdf'
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    nodes: {exodus: exodus-two-hexes.g}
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
  format: [vtu, netcdf]
  fields: {every: 5}
  history: {every: 1}
