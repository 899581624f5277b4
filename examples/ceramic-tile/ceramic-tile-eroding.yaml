# ceramic-tile.yaml with an eroding rod: the tungsten heavy alloy yields (Mitchell's
# elastic-plastic state, Johnson-Cook's initial yield stress of the alloy) and its bonds break at a
# critical stretch, so that the rod loses mass as the experiment's did (10.6 -> 6.4 g). The tile,
# the contact and the rod's elastic constants are those of the study's model (ceramic-tile.yaml).
# peridot post fragments OUT --block rod gives the residual rod (the largest fragment of the rod).
# Experiment: exit velocity 682 m/s, residual rod 6.4 g, 17 / 19 radial cracks, hole radii
# 22 / 29 mm (front / back).
# Full resolution: tile 150 x 150 x 19 nodes (dx = 0.672 mm, delta = 2.017 mm, jitter +-5%),
# rod dx = 0.4 mm, delta = 1.201 mm.
title: ceramic tile with an eroding rod, full resolution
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
  wha:                  # tungsten heavy alloy (see README.md, "Eroding rod", for the sources)
    model: elastic_plastic   # Mitchell's state-based J2: von Mises with radial return
    density: 17600
    youngs_modulus: 360.0e9
    poissons_ratio: 0.29
    yield_stress: 1.506e9    # Johnson-Cook A of the tungsten alloy (Johnson & Cook 1983)
    hardening_modulus: 5.0e8 # secant of B eps^n (B = 177 MPa, n = 0.12) up to eps = 0.3
    failure: {critical_stretch: 0.10}   # chosen to the residual rod mass (README.md)
blocks:
  - name: tile
    material: alumina
    horizon: 2.017e-3
    shape: {box: {min: [-0.0504, -0.0504, 0], max: [0.0504, 0.0504, 0.0127]}}
  - name: rod
    material: wha
    spacing: 4.0e-4
    horizon: 1.201e-3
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
  directory: out/ceramic-tile-eroding
  fields: {every: 300}
  history: {every: 10}
  fragments: {every: 100}   # peridot post fragments OUT --block rod: the residual rod
