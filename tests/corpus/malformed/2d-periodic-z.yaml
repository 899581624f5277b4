# A 2D model periodic in z, where it has one layer of nodes.
# expect: error
# where: 9 discretization.periodic
# says: only x and y can be periodic
discretization:
  dimension: 2
  thickness: 1.0e-3
  spacing: 1.0e-3
  periodic: [x, z]
blocks:
  - {name: cell, material: m, shape: {rectangle: {min: [0, 0], max: [0.008, 0.008]}}}
materials:
  m: {model: pmb, density: 2200, youngs_modulus: 1.0e10}
solver: {time_step: 1.0e-7, steps: 5}
output: {directory: out-corpus, fields: {every: 5}}
