# A periodic axis whose box (8 mm) is not longer than two horizons (2 x 4.5 mm): a node would
# bond to two images of one node.
# expect: error
# where: 6 discretization.periodic
# says: 0.008 m long along y, not longer than two horizons (2 x 0.0045 m)
discretization: {spacing: 1.0e-3, horizon: 4.5e-3, periodic: [y]}
blocks:
  - {name: cell, material: m, shape: {box: {min: [0, 0, 0], max: [0.012, 0.008, 0.012]}}}
materials:
  m: {model: pmb, density: 2200, youngs_modulus: 1.0e10}
solver: {time_step: 1.0e-7, steps: 5}
output: {directory: out-corpus, fields: {every: 5}}
