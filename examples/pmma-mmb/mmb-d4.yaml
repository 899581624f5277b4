# MMB (mixed-mode bending) of PMMA: the 2D plane-strain SEN(B) slice of
# examples/pmma-senb/senb-2d.yaml with its notch moved d = 4 mm off the load line (mixed mode I +
# II); the specimen of examples/pmma-senb/senb.yaml. W = 8 mm, S = 32 mm, length 36 mm, a/W = 0.3,
# LPS K = 3.9 GPa, G = 0.93 GPa, delta = 0.754 mm (3.015 dx), dx = 0.25 mm, critical stretch
# 1.3e-2. Three-point bending under displacement control: the load pin at the top centre moves
# down 0.8 mm over 80 load steps; the support pins at x = +-16 mm hold the bottom edge. The
# supports are rollers, as in senb-2d.yaml: the bottom row of nodes within 0.3 mm of x = +-16 mm
# (2 nodes at dx = 0.25 mm). A wider held patch restrains the beam's rotation at the supports
# (examples/pmma-senb/README.md, "J-integral").
title: PMMA MMB, 2D plane strain, W = 8 mm, a/W = 0.3, crack offset d = 4 mm
discretization:
  dimension: 2
  thickness: 4.0e-3
  plane: strain
  spacing: 2.5e-4
  horizon_factor: 3.015
blocks:
  - name: beam
    material: pmma
    shape: {rectangle: {min: [-0.018, 0], max: [0.018, 0.008]}}
materials:
  pmma:
    model: lps
    density: 1180
    bulk_modulus: 3.9e9
    shear_modulus: 0.93e9
    failure: {critical_stretch: 1.3e-2}
precracks:
  - segment: {start: [0.004, -0.001], end: [0.004, 0.0024]}  # a = 0.3 W, offset d
node_sets:
  support_left:  {block: beam, rectangle: {min: [-0.0163, 0], max: [-0.0157, 0.0003]}}
  support_right: {block: beam, rectangle: {min: [0.0157, 0], max: [0.0163, 0.0003]}}
  load_pin:      {block: beam, rectangle: {min: [-0.000375, 0.0075], max: [0.000375, 0.008]}}
boundary_conditions:
  - {node_set: support_left, displacement: {x: 0, y: 0}}
  - {node_set: support_right, displacement: {y: 0}}
  - {node_set: load_pin, displacement: {y: "-8.0e-4 * t"}}
solver:
  type: quasi_static
  steps: 80
  method: newton
  tolerance: 1.0e-6
  on_failure: continue
output:
  directory: out/mmb-d4
  fields: {every: 5}
