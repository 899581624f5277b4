# An Exodus mesh given with a key of another kind of node source.
# expect: error
# where: 11 blocks[0].nodes.group
# says: does not go with 'exodus'
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    nodes: {exodus: exodus-two-hexes.g, group: body}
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
