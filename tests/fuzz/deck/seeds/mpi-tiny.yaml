# Three nodes on a line: with more ranks than nodes some ranks own nothing.
discretization: {spacing: 1.0e-3, horizon_factor: 2.5}
blocks:
  - {name: bar, material: m, shape: {box: {min: [0, 0, 0], max: [0.003, 0.001, 0.001]}}}
materials:
  m: {model: pmb, density: 1000, youngs_modulus: 1.0e9}
initial_conditions:
  - {block: bar, velocity: ["100 * (x - 0.0015)", 0, 0]}
solver: {steps: 20, time_step: 1.0e-8}
output: {fields: {every: 10}, history: {every: 5}}
