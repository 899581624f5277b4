# An Exodus mesh that is garbage bytes behind a netCDF-like start.
# expect: error
# where: 13 blocks[0].nodes.exodus
# says: exodus-garbage.g' is not an Exodus II file
# says: expected an Exodus II mesh
# requires: exodus
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    nodes: {exodus: exodus-garbage.g}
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
