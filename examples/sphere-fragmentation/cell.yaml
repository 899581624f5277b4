# The expanding sphere's material in a periodic cell (discretization.periodic): a 48 mm cube
# that repeats along x, y and z and stretches at edot = 250 1/s, its nodes given
# v = edot (x - c). No node is near a free surface, so the cell is the cleanest Grady-Kipp
# experiment: what breaks it is the strength's scatter and the cracks' unloading alone.
# sweep.sh runs it over strain rates and spacings (DECK=cell.yaml).
title: Alumina periodic cell expanding at 250 1/s
discretization:
  spacing: 2.0e-3
  horizon_factor: 3.015
  periodic: {axes: [x, y, z], strain_rate: 250}
blocks:
  - name: cell
    material: alumina
    shape: {box: {min: [-0.024, -0.024, -0.024], max: [0.024, 0.024, 0.024]}}
materials:
  alumina:
    model: pmb
    density: 3900
    bulk_modulus: 220.0e9
    failure: {fracture_energy: 53.5, weibull_modulus: 3, strength_seed: 1}
initial_conditions:
  - {block: cell, velocity: ["250*x", "250*y", "250*z"]}
solver: {final_time: 4.0e-5}
output:
  directory: out/sphere-fragmentation-cell
  fields: {every: 100}
  history: {every: 10}
  fragments: {every: 100}
