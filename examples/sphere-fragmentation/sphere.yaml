# A brittle sphere expanding uniformly (EMU's fragmentation problem, Silling's seed): the seed-003
# alumina (REFERENCE.md: rho 3900, K 220 GPa, G0 53.5 J/m^2) as PMB with a statistical strength
# (Weibull modulus 3), radius 40 mm, given v = edot (x - c) at t = 0 with edot = 250 1/s. The
# fragments and their statistics come out every 100 steps; `peridot post fragments` compares
# their sizes with the Grady size, 17.4 mm at 250 1/s. sweep.sh runs the rate sweep.
title: Alumina sphere expanding at 250 1/s
discretization: {spacing: 2.0e-3, horizon_factor: 3.015}
blocks:
  - {name: sphere, material: alumina, shape: {sphere: {center: [0, 0, 0], radius: 0.04}}}
materials:
  alumina:
    model: pmb
    density: 3900
    bulk_modulus: 220.0e9
    failure: {fracture_energy: 53.5, weibull_modulus: 3, strength_seed: 1}
initial_conditions:
  - {block: sphere, velocity: ["250*x", "250*y", "250*z"]}
solver: {final_time: 6.0e-5}
output:
  directory: out/sphere-fragmentation
  fields: {every: 100}
  history: {every: 10}
  fragments: {every: 100}
