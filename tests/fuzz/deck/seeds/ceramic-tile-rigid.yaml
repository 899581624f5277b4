# Rigid-rod variant (Peridigm could not model one). Tungsten heavy alloy rod (6 mm diameter, 20 mm long) at 903.9 m/s, normal to a free alumina
# tile 100.8 x 100.8 x 12.7 mm (Coors AD995 CAP3): the state-based PD model of the ceramic-tile
# study (LPS in both bodies, no failure in the rod, short-range contact), at its resolution:
# tile 150 x 150 x 19 nodes (dx = 0.672 mm, delta = 2.017 mm, jitter +-5% of dx), rod dx = 0.4 mm,
# delta = 1.201 mm. Experiment: exit velocity 682 m/s, 17 / 19 radial cracks, hole radii 22 / 29 mm
# (front / back); Peridigm: 730 m/s, 14 / 12, 17 / 25 mm.
title: ceramic tile, rigid rod, full resolution
discretization:
  spacing: 6.72e-4
  jitter: 0.05
  seed: 1
materials:
  alumina:              # AD995 (study): K = 220 GPa, G = 152 GPa, G0 = 53.5 J/m^2
    model: lps
    density: 3900
    bulk_modulus: 220.0e9
    shear_modulus: 152.0e9
    failure: {critical_stretch: 2.6523e-4}   # the study's s0 = sqrt(5 G0 / (9 K delta))
  wha:                  # tungsten heavy alloy; E is our assumption (the study gives rho and nu)
    model: lps
    density: 17600
    youngs_modulus: 360.0e9
    poissons_ratio: 0.29
blocks:
  - name: tile
    material: alumina
    horizon: 2.017e-3
    shape: {box: {min: [-0.0504, -0.0504, 0], max: [0.0504, 0.0504, 0.0127]}}
  - name: rod
    material: wha
    spacing: 4.0e-4
    horizon: 1.201e-3
    rigid: true
    # 2.2 mm above the tile (more than the tile's horizon: no bonds between the bodies)
    shape: {cylinder: {base: [0, 0, 0.0149], axis: [0, 0, 1], radius: 3.0e-3, length: 0.02}}
initial_conditions:
  - {block: rod, velocity: [0, 0, -903.9]}
contact:
  form: peridigm
  # The study's parameters. As in Peridigm, each pair takes 9k/(pi delta^5) once with the tile's
  # horizon and once with the rod's (see docs/theory.md, Contact).
  radius: 1.0e-3
  spring_constant: 0.9e10
  search_radius: 1.5e-3
  search_every: 10
  pairs: [[tile, rod]]
solver:
  final_time: 4.5e-5
output:
  directory: out/ceramic-tile-rigid
  fields: {every: 300}
  history: {every: 10}
