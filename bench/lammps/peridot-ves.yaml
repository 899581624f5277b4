title: LAMMPS examples/peri lattice, ves, smooth initial velocity field, no failure
discretization: {spacing: 0.0005, horizon: 0.0015001, partial_volume: linear}
blocks:
  - {name: target, material: m, nodes: {file: nodes.txt}}
materials:
  m: {model: viscoelastic, density: 2200.0, bulk_modulus: 14900000000.0, shear_modulus: 14900000000.0, relaxation_fraction: 0.5, relaxation_time: 1e-06, failure: {critical_stretch: 1.0}}
# LAMMPS's pair styles always apply their short-range force (15 c V_j (R - r)/delta for
# r < min(0.9 |xi|, 1.35 lc)); Peridot's contact is its counterpart (no pair comes that close here).
contact: {form: pmb, radius: 0.000675, spring_constant: 14900000000.0, horizon: 0.0015001,
          search_every: 1000, pairs: [[target, target]]}
initial_conditions:
  - {block: target, velocity: ["500.0 * 1.25 * x", "500.0 * (-0.75) * (y + 0.0025)", "500.0 * 0.25 * z"]}
solver: {type: explicit, time_step: 1e-07, steps: 1000}
output: {fields: {every: 100}, history: {every: 100}}
