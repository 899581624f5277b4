# A4PB (asymmetric four-point bending) of PMMA, the specimen of the PMMA mixed-mode study
# (ECF21, 2016; shared/REFERENCE.md): W = 16 mm, B = 8 mm, a/W = 0.3, inner load points
# b1 = 24 mm and outer b2 = 40 mm from the centre line of the loading, the notch c = 6 mm off
# that line, at x = -c, on the side where the moment M = Q c opens it. 2D plane strain slice
# of thickness B; LPS K = 3.9 GPa, G = 0.93 GPa, critical stretch 1.3e-2. dx = 0.5 mm, delta = 3.015 dx = 1.51 mm: the same nodes per W (32) and delta/W
# as the SEN(B) and MMB examples (W = 8 mm at dx = 0.25 mm), so this is their lattice scaled to
# W = 16 mm (the seed's delta = 0.75 mm would need 4x the nodes).
# Loading: the beam, 88 mm long (x = -44..44 mm), sits on supports at x = +24 (inner) and
# x = -40 mm (outer) on its bottom face; the loading fixture presses at x = -24 (inner) and
# x = +40 mm (outer) on its top face. The fixture pivots, so the inner pin carries
# P b2/(b1 + b2) = 0.625 P and the outer P b1/(b1 + b2) = 0.375 P, and the shear between the
# inner points is Q = P (b2 - b1)/(b1 + b2) = P/4, the moment at the notch M = Q c. A pivot is
# not a boundary condition here: the two top pins move down in the fixed ratio
# u_inner/u_outer = 1.226 that gives that split on the notched beam (from two linear runs, README);
# a4pb_plot.py prints the split the run had at the peak. The bending moment peaks at the inner
# pins (|M| = 0.375 P x 16 mm there against Qc = 0.25 P c at the notch), where the bond
# model's tensile strength, about E' s_c = 40 MPa, is below PMMA's (about 70 MPa): with bonds
# free to break everywhere the beam broke under the inner load pin before the notch grew
# (measured), so bonds break only within 10 mm of the notch (no_fail outside it); the crack
# from the notch stays inside that zone. The four pins are rollers: the row of nodes on the face
# within 0.6 mm of the pin's x (2 nodes at dx = 0.5 mm and at 1 mm), as the SEN(B) deck's
# supports; wider held patches restrain the beam's rotation at the pins
# (examples/pmma-senb/README.md, "J-integral").
title: PMMA A4PB, 2D plane strain, W = 16 mm, a/W = 0.3, c = 6 mm
discretization:
  dimension: 2
  thickness: 8.0e-3
  plane: strain
  spacing: 5.0e-4
  horizon_factor: 3.015
blocks:
  - name: beam
    material: pmma
    shape: {rectangle: {min: [-0.044, 0], max: [0.044, 0.016]}}
materials:
  pmma:
    model: lps
    density: 1180
    bulk_modulus: 3.9e9
    shear_modulus: 0.93e9
    failure: {critical_stretch: 1.3e-2}
precracks:
  - segment: {start: [-0.006, -0.001], end: [-0.006, 0.0048]}   # a = 0.3 W at x = -c
node_sets:
  support_inner: {block: beam, rectangle: {min: [0.0234, 0], max: [0.0246, 0.0006]}}
  support_outer: {block: beam, rectangle: {min: [-0.0406, 0], max: [-0.0394, 0.0006]}}
  load_inner:    {block: beam, rectangle: {min: [-0.0246, 0.0154], max: [-0.0234, 0.016]}}
  load_outer:    {block: beam, rectangle: {min: [0.0394, 0.0154], max: [0.0406, 0.016]}}
  outside_notch_zone:   # bonds break only within 10 mm of the notch (x = -c +- 10 mm)
    block: beam
    difference:
      - {rectangle: {min: [-0.044, 0], max: [0.044, 0.016]}}
      - {rectangle: {min: [-0.016, 0], max: [0.004, 0.016]}}
no_fail: [outside_notch_zone]
boundary_conditions:
  - {node_set: support_inner, displacement: {x: 0, y: 0}}
  - {node_set: support_outer, displacement: {y: 0}}
  - {node_set: load_inner, displacement: {y: "-1.226 * 1.2e-3 * t"}}
  - {node_set: load_outer, displacement: {y: "-1.2e-3 * t"}}
solver:
  type: quasi_static
  steps: 60
  method: newton
  tolerance: 1.0e-6
  on_failure: continue
output:
  directory: out/a4pb-c6
  fields: {every: 2}
