# A periodic axis listed twice.
# expect: error
# where: 7 discretization.periodic.axes
# says: axis x is listed twice
discretization:
  spacing: 1.0e-3
  periodic: {axes: [x, y, x], strain_rate: 100}
blocks:
  - {name: cell, material: m, shape: {box: {min: [0, 0, 0], max: [0.008, 0.008, 0.008]}}}
materials:
  m: {model: pmb, density: 2200, youngs_modulus: 1.0e10}
solver: {time_step: 1.0e-7, steps: 5}
output: {directory: out-corpus, fields: {every: 5}}
