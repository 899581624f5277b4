# A pressure on a block read from a node file: its nodes carry no lattice facets.
# expect: error
# where: 16 boundary_conditions[0].pressure
# says: comes from a node file
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    nodes: {file: pressure-node-file.txt}
materials:
  steel: {model: pmb, density: 8000, youngs_modulus: 191.0e9}
boundary_conditions:
  - block: plate
    pressure: 1.0e6
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
