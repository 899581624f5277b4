discretization: {spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.1, partial_volume: linear}
blocks:
  - {name: plate, material: m, shape: {box: {min: [0, 0, 0], max: [0.03, 0.02, 0.004]}}}
materials:
  m: {model: lps, density: 2440, youngs_modulus: 72.0e9, poissons_ratio: 0.22,
      influence_function: linear, thermal_expansion: 1.0e-5, failure: {critical_stretch: 2.0e-3}}
precracks:
  - {rectangle: {corner: [0, 0.01, -1], edge1: [0.01, 0, 0], edge2: [0, 0, 3]}}
initial_conditions:
  - {block: plate, velocity: [0, "2e3*(y-0.01)", 0]}
boundary_conditions:
  - {block: plate, temperature_change: "50*x/0.03"}
solver: {final_time: 4.0e-6}
output: {fields: {every: 10}, history: {every: 5}}
