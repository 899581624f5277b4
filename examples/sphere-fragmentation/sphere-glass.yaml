# sphere.yaml in soda-lime glass, the issue's second material: the glass of Ha & Bobaru 2010
# (REFERENCE.md: rho 2440, E 72 GPa, G0 3.8 J/m^2; PMB fixes nu at 1/4, so K = E/1.5 = 48 GPa)
# with the same statistical strength (Weibull modulus 3). Its Grady size at 250 1/s is
# (24 G0/(rho edot^2))^(1/3) = 8.4 mm, against the alumina's 17.4 mm. sweep.sh runs the sweep
# (DECK=sphere-glass.yaml G0=3.8 RHO=2440).
title: Soda-lime glass sphere expanding at 250 1/s
discretization: {spacing: 2.0e-3, horizon_factor: 3.015}
blocks:
  - {name: sphere, material: glass, shape: {sphere: {center: [0, 0, 0], radius: 0.04}}}
materials:
  glass:
    model: pmb
    density: 2440
    youngs_modulus: 72.0e9
    failure: {fracture_energy: 3.8, weibull_modulus: 3, strength_seed: 1}
initial_conditions:
  - {block: sphere, velocity: ["250*x", "250*y", "250*z"]}
solver: {final_time: 6.0e-5}
output:
  directory: out/sphere-fragmentation-glass
  fields: {every: 100}
  history: {every: 10}
  fragments: {every: 100}
