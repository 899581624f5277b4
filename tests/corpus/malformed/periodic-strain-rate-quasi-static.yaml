# A periodic cell's strain rate in a quasi-static run, which does not follow its images in time.
# expect: error
# where: 7 discretization.periodic.axes
# says: only the explicit solver follows
discretization:
  spacing: 1.0e-3
  periodic: {axes: [x, y], strain_rate: 100}
blocks:
  - {name: cell, material: m, shape: {box: {min: [0, 0, 0], max: [0.008, 0.008, 0.008]}}}
materials:
  m: {model: pmb, density: 2200, youngs_modulus: 1.0e10}
node_sets:
  bottom: {box: {min: [0, 0, 0], max: [0.008, 0.008, 0.001]}}
boundary_conditions:
  - {node_set: bottom, displacement: [0, 0, 0]}
solver: {type: quasi_static, final_time: 1.0, steps: 2}
output: {directory: out-corpus, fields: {every: 1}}
