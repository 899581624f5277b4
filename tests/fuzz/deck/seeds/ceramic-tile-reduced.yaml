# Tungsten heavy alloy rod (6 mm diameter, 20 mm long) at 903.9 m/s, normal to a free alumina
# tile 100.8 x 100.8 x 12.7 mm (Coors AD995 CAP3): the state-based PD model of the ceramic-tile
# study (LPS in both bodies, no failure in the rod, short-range contact), at its resolution:
# tile 150 x 150 x 19 nodes (dx = 0.672 mm, delta = 2.017 mm, jitter +-5% of dx), rod dx = 0.4 mm,
# delta = 1.201 mm. Experiment: exit velocity 682 m/s, 17 / 19 radial cracks, hole radii 22 / 29 mm
# (front / back); Peridigm: 730 m/s, 14 / 12, 17 / 25 mm.
# REDUCED: dx and delta doubled (s0 from G0 at the doubled horizon, the contact radii
# doubled too): 75 x 75 x 9
# tile nodes, rod dx = 0.8 mm. Runs in minutes on 2 cores.
title: ceramic tile, reduced resolution (dx doubled)
discretization:
  spacing: 1.344e-3
  jitter: 0.05
  seed: 1
materials:
  alumina:              # AD995 (study): K = 220 GPa, G = 152 GPa, G0 = 53.5 J/m^2
    model: lps
    density: 3900
    bulk_modulus: 220.0e9
    shear_modulus: 152.0e9
    failure: {fracture_energy: 53.5}   # s0 = sqrt(5 G0 / (9 K delta)) at the doubled horizon
  wha:                  # tungsten heavy alloy; E is our assumption (the study gives rho and nu)
    model: lps
    density: 17600
    youngs_modulus: 360.0e9
    poissons_ratio: 0.29
blocks:
  - name: tile
    material: alumina
    horizon: 4.034e-3
    shape: {box: {min: [-0.0504, -0.0504, 0], max: [0.0504, 0.0504, 0.0127]}}
  - name: rod
    material: wha
    spacing: 8.0e-4
    horizon: 2.402e-3
    # 4.5 mm above the tile (more than the tile's horizon: no bonds between the bodies)
    shape: {cylinder: {base: [0, 0, 0.0172], axis: [0, 0, 1], radius: 3.0e-3, length: 0.02}}
initial_conditions:
  - {block: rod, velocity: [0, 0, -903.9]}
contact:
  form: peridigm
  # The study's spring constant; the contact and search radii doubled with the spacing (the
  # study's 1 mm radius is 1.5 tile spacings), so that a tile node meets as many rod nodes
  # within the radius as at full resolution.
  radius: 2.0e-3
  spring_constant: 0.9e10
  search_radius: 3.0e-3
  search_every: 10
  pairs: [[tile, rod]]
solver:
  final_time: 4.5e-5
output:
  directory: out/ceramic-tile-reduced
  fields: {every: 150}
  history: {every: 10}
