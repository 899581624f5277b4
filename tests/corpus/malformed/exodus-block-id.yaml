# An element block id that the Exodus mesh does not have.
# expect: error
# where: 13 blocks[0].nodes.block_id
# says: has no element block with id 7
# says: its blocks: 1 (block_1)
# requires: exodus
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    nodes: {exodus: exodus-two-hexes.g, block_id: 7}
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
