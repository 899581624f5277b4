# The LAMMPS Silling-Askari failure (per-node s0 that neighbours read: exchanged each step)
# with the breaking step's force, on a plate struck at one edge.
discretization: {spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.1, seed: 2}
blocks:
  - {name: plate, material: m, shape: {box: {min: [0, 0, 0], max: [0.03, 0.02, 0.004]}}}
materials:
  m: {model: pmb, density: 2200, youngs_modulus: 1.0e10,
      failure: {critical_stretch: 1.5e-3, alpha: 0.25, force_on_breaking_step: true}}
precracks:
  - {rectangle: {corner: [0, 0.01, -1], edge1: [0.012, 0, 0], edge2: [0, 0, 3]}}
initial_conditions:
  - {block: plate, velocity: [0, "3e3*(y-0.01)", 0]}
solver: {final_time: 5.0e-6}
output: {fields: {every: 20}, history: {every: 5}}
