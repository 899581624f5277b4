# Centre-cracked plate for the J-integral (tests/physics/test_jintegral.cpp, docs/validation.md):
# W = 81 mm wide, H = 160 mm high, a central crack 2a = 41 mm along y = 0 (a/W = 0.253), 2D LPS
# (K = 3.9 GPa, G = 0.93 GPa: PMMA) in plane stress, thickness 1 mm, dx = 0.5 mm,
# delta = 3.015 dx, linear partial volumes. Displacement-controlled frictionless grips: the top
# and bottom layers one horizon deep move +-40 um in y (1 load step, Newton; no failure), free
# in x but for the grip nodes within a spacing of x = 0, which the symmetry holds at u_x = 0
# (no rigid-body mode).
# The stress is the top grip's reaction over W B (history.csv, top_reaction_y).
title: centre-cracked plate, LPS, plane stress
discretization:
  dimension: 2
  thickness: 1.0e-3
  plane: stress
  spacing: 5.0e-4
  horizon_factor: 3.015
  partial_volume: linear   # the plate's moduli within 0.5% of the material's (none: +4%)
blocks:
  - name: plate
    material: pmma
    shape: {rectangle: {min: [-0.0405, -0.08], max: [0.0405, 0.08]}}
materials:
  pmma:
    model: lps
    density: 1180
    bulk_modulus: 3.9e9
    shear_modulus: 0.93e9
precracks:
  - segment: {start: [-0.0205, 0], end: [0.0205, 0]}
node_sets:
  top:        {block: plate, rectangle: {min: [-0.041, 0.0785], max: [0.041, 0.081]}}
  bottom:     {block: plate, rectangle: {min: [-0.041, -0.081], max: [0.041, -0.0785]}}
  top_mid:    {block: plate, rectangle: {min: [-0.0005, 0.0785], max: [0.0005, 0.081]}}
  bottom_mid: {block: plate, rectangle: {min: [-0.0005, -0.081], max: [0.0005, -0.0785]}}
boundary_conditions:
  - {node_set: top, displacement: {y: "4.0e-5 * t"}}
  - {node_set: bottom, displacement: {y: "-4.0e-5 * t"}}
  - {node_set: top_mid, displacement: {x: 0}}
  - {node_set: bottom_mid, displacement: {x: 0}}
solver:
  type: quasi_static
  steps: 1
  method: newton
  tolerance: 1.0e-8
output:
  directory: out/ccp
  fields: {every: 1}
