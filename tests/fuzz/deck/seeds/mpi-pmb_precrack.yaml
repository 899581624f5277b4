discretization: {spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.1, seed: 5}
blocks:
  - {name: plate, material: steel, shape: {box: {min: [0, 0, 0], max: [0.04, 0.02, 0.004]}}}
materials:
  steel: {model: pmb, density: 8000, youngs_modulus: 191.0e9, failure: {fracture_energy: 2000}}
precracks:
  - {rectangle: {corner: [0, 0.01, -1], edge1: [0.015, 0, 0], edge2: [0, 0, 3]}}
node_sets:
  impact: {block: plate, box: {min: [0, 0.005, 0], max: [0.002, 0.015, 0.004]}}
initial_conditions:
  - {node_set: impact, velocity: [30, 0, 0]}
boundary_conditions:
  - {node_set: impact, velocity: {x: "30"}}
solver: {final_time: 6.0e-6}
output: {fields: {every: 10}, history: {every: 5}}
