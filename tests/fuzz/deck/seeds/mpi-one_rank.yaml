# A plate of 200 nodes for the one-rank failures (tests/mpi/one_rank_fails.sh): a frame every
# 5 steps, and a body force that turns NaN from step 3 on the nodes at x > 8.5 mm only, which
# only the ranks that own them evaluate.
discretization: {spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: plate, material: steel, shape: {box: {min: [0, 0, 0], max: [0.01, 0.01, 0.002]}}}
materials:
  steel: {model: pmb, density: 8000, youngs_modulus: 191.0e9}
initial_conditions:
  - {block: plate, velocity: ["x", 0, 0]}
solver: {time_step: 1.0e-8, steps: 20}
output: {fields: {every: 5}, history: {every: 1}}
