# A periodic cell (x, y and z) expanding at 500 1/s with a statistical strength: the images of
# the nodes near the faces come from other ranks as well as from the rank's own nodes, and the
# cell breaks into fragments that wrap across the faces. Every output must be the same on any
# number of ranks (and on restart).
discretization: {spacing: 1.0e-3, horizon_factor: 3.015,
                 periodic: {axes: [x, y, z], strain_rate: 500}}
blocks:
  - {name: cell, material: m, shape: {box: {min: [0, 0, 0], max: [0.012, 0.01, 0.008]}}}
materials:
  m: {model: pmb, density: 2200, youngs_modulus: 1.0e10,
      failure: {critical_stretch: 1.0e-3, weibull_modulus: 4, strength_seed: 3}}
initial_conditions:
  - {block: cell, velocity: ["500*(x-0.006)", "500*(y-0.005)", "500*(z-0.004)"]}
solver: {time_step: 1.0e-7, steps: 30}
output: {fields: {every: 10}, history: {every: 5}, fragments: {every: 5}}
