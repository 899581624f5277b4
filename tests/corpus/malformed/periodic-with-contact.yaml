# Node-to-node contact in a periodic cell, which it does not reach across yet.
# expect: error
# where: 10 contact
# says: does not reach across a periodic cell's faces yet
discretization: {spacing: 1.0e-3, periodic: [x, y]}
blocks:
  - {name: cell, material: m, shape: {box: {min: [0, 0, 0], max: [0.008, 0.008, 0.008]}}}
materials:
  m: {model: pmb, density: 2200, youngs_modulus: 1.0e10}
contact: {radius: 0.5e-3, spring_constant: 1.0e10}
solver: {time_step: 1.0e-7, steps: 5}
output: {directory: out-corpus, fields: {every: 5}}
