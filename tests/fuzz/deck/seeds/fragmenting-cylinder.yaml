# Peridigm's fragmenting cylinder: a steel shell (outer radius 25 mm, inner 20 mm, 100 mm tall)
# is given an outward radial velocity that peaks at mid-height, 200 m/s, and an axial
# stretching velocity; it expands, necks and breaks into fragments. LPS with a critical
# stretch of 0.02 (shared/REFERENCE.md). Lengths in m.
title: Fragmenting cylinder, LPS, spacing delta/3
discretization: {spacing: 1.39154e-3, horizon: 4.17462e-3, jitter: 0.1, seed: 1}
blocks:
  - name: cylinder
    material: steel
    shape: {cylinder: {base: [0, 0, 0], axis: [0, 0, 1], radius: 0.025, inner_radius: 0.020, length: 0.1}}
materials:
  steel:
    model: lps
    density: 7800
    bulk_modulus: 130.0e9
    shear_modulus: 78.0e9
    failure: {critical_stretch: 0.02}
initial_conditions:
  - block: cylinder
    velocity:
      - "(200 - 50*((z/0.05) - 1)^2) * x / sqrt(x^2 + y^2)"
      - "(200 - 50*((z/0.05) - 1)^2) * y / sqrt(x^2 + y^2)"
      - "100*((z/0.05) - 1)"
solver: {type: explicit, final_time: 2.5e-4, safety_factor: 0.8}
output:
  directory: out/fragmenting-cylinder
  fields: {every: 100}
  history: {every: 10}
