# A periodic axis that is not x, y or z.
# expect: error
# where: 5 discretization.periodic
# says: expected x, y or z, got 'w'
discretization: {spacing: 1.0e-3, periodic: [x, w]}
blocks:
  - {name: cell, material: m, shape: {box: {min: [0, 0, 0], max: [0.008, 0.008, 0.008]}}}
materials:
  m: {model: pmb, density: 2200, youngs_modulus: 1.0e10}
solver: {time_step: 1.0e-7, steps: 5}
output: {directory: out-corpus, fields: {every: 5}}
