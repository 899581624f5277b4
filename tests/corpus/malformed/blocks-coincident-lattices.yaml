# Two blocks whose lattices share points (the same spacing, cells aligned): coincident nodes.
# expect: error
# where: 14 blocks.insert
# says: node 44 of block 'plate' (lattice point 44 of the block) at (0.0045, 0.0045, 0.0005)
# says: of block 'insert' (lattice point 0 of the block)
# says: coincide
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    shape: {box: {min: [0, 0, 0], max: [0.01, 0.01, 0.002]}}
  - name: insert
    material: steel
    shape: {box: {min: [0.004, 0.004, 0], max: [0.006, 0.006, 0.002]}}
materials:
  steel:
    model: pmb
    density: 8000
    youngs_modulus: 191.0e9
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
