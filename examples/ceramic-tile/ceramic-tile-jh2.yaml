# ceramic-tile-eroding.yaml with a JH-2 tile: the alumina is a correspondence solid
# with the Johnson-Holmquist ceramic model (classical model jh2, material/jh2.hpp): a
# pressure-dependent strength that falls from the intact to the fractured curve as damage grows
# with plastic strain, so that the comminuted ceramic under the rod keeps a strength that grows
# with pressure. The AD995 set is the study's (shared/REFERENCE.md, "JH-2 for AD995"; HEL 19 GPa
# as printed); T is not in it (see README.md, "JH-2 tile"). Bonds still break at the tile's
# critical stretch (s0 from G0) on their total stretch, as in the LPS tile. The zero-energy
# control is the default (silling, C = 0.5). The rod, the contact and the tile's elastic
# constants are those of ceramic-tile-eroding.yaml.
# Experiment: exit velocity 682 m/s, residual rod 6.4 g, 17 / 19 radial cracks, hole radii
# 22 / 29 mm (front / back).
# Full resolution: tile 150 x 150 x 19 nodes (dx = 0.672 mm, delta = 2.017 mm, jitter +-5%),
# rod dx = 0.4 mm, delta = 1.201 mm. Not run to the end (README.md, "JH-2 tile").
title: ceramic tile (JH-2) with an eroding rod, full resolution
discretization:
  spacing: 6.72e-4
  jitter: 0.05
  seed: 1
materials:
  alumina:              # AD995 (study): K = 220 GPa, G = 152 GPa, G0 = 53.5 J/m^2
    model: correspondence
    density: 3900
    bulk_modulus: 220.0e9   # JH-2's K1 (220.24 GPa in the set; K2 = K3 = 0)
    shear_modulus: 152.0e9
    classical:
      model: jh2
      hugoniot_elastic_limit: 19.0e9        # as printed in the study's Table 2
      hel_pressure: 1.46e9
      hydrostatic_tensile_strength: 0.262e9 # not in the set: CoorsTek AD-995 (README.md)
      intact_coefficient: 0.93              # A
      intact_exponent: 0.6                  # N
      fractured_coefficient: 0.31           # B
      fractured_exponent: 0.6               # M
      fractured_strength_max: 0.2           # SFMAX
      damage_coefficient: 0.005             # D1
      damage_exponent: 1                    # D2 (C = 0: no rate term; beta = 1 bulking left out)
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
  directory: out/ceramic-tile-jh2
  fields: {every: 300}
  history: {every: 10}
  fragments: {every: 100}   # peridot post fragments OUT --block rod: the residual rod
