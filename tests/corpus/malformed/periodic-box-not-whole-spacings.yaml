# A periodic block whose length along x (8.4 mm) is not a whole number of its 1 mm spacings:
# the nodes across the periodic face would be 1.4 mm apart.
# expect: error
# where: 8 blocks.cell
# says: not a whole number of its spacings (0.001 m)
discretization: {spacing: 1.0e-3, periodic: [x]}
blocks:
  - {name: cell, material: m, shape: {box: {min: [0, 0, 0], max: [0.0084, 0.008, 0.008]}}}
materials:
  m: {model: pmb, density: 2200, youngs_modulus: 1.0e10}
solver: {time_step: 1.0e-7, steps: 5}
output: {directory: out-corpus, fields: {every: 5}}
