# SEN(B) of PMMA (ECF21 2016 mixed-mode study; shared/REFERENCE.md): W = 8 mm, B = 4 mm,
# S = 32 mm (length 36 mm), a/W = 0.3, LPS K = 3.9 GPa, G = 0.93 GPa, delta = 0.754 mm
# (3.015 dx), dx = 0.25 mm, critical stretch 1.3e-2. Half the thickness is modelled
# (0 <= z <= 2 mm): the layer of nodes next to the mid-plane z = 0 is held in z (the symmetry
# condition, applied on the first layer at z = dx/2). Three-point bending through node sets at
# the pins; the load of the whole specimen is twice the load_pin reaction.
# 36,864 nodes, 3.7 million bonds: relaxation (Newton's LPS tangent in 3D is too large).
title: PMMA SEN(B), 3D half thickness, W = 8 mm, a/W = 0.3
discretization:
  spacing: 2.5e-4
  horizon_factor: 3.015
blocks:
  - name: beam
    material: pmma
    shape: {box: {min: [-0.018, 0, 0], max: [0.018, 0.008, 0.002]}}
materials:
  pmma:
    model: lps
    density: 1180
    bulk_modulus: 3.9e9
    shear_modulus: 0.93e9
    failure: {critical_stretch: 1.3e-2}
precracks:   # a = 0.3 W from the bottom edge, through the thickness
  - rectangle: {corner: [0, -0.001, -0.001], edge1: [0, 0.0034, 0], edge2: [0, 0, 0.004]}
node_sets:
  symmetry:      {block: beam, box: {min: [-0.018, 0, 0], max: [0.018, 0.008, 0.00025]}}
  support_left:  {block: beam, box: {min: [-0.016375, 0, 0], max: [-0.015625, 0.0005, 0.002]}}
  support_right: {block: beam, box: {min: [0.015625, 0, 0], max: [0.016375, 0.0005, 0.002]}}
  load_pin:      {block: beam, box: {min: [-0.000375, 0.0075, 0], max: [0.000375, 0.008, 0.002]}}
boundary_conditions:
  - {node_set: symmetry, displacement: {z: 0}}
  - {node_set: support_left, displacement: {x: 0, y: 0}}
  - {node_set: support_right, displacement: {y: 0}}
  - {node_set: load_pin, displacement: {y: "-4.0e-4 * t"}}
solver:
  type: quasi_static
  steps: 80
  method: relaxation
  tolerance: 1.0e-5
  on_failure: continue
  # A running crack breaks its bonds within the relaxation (one re-solve per row of bonds would
  # cost about a thousand iterations each), and a solve stops at 30,000 iterations.
  break_during_relaxation: 1.0e-4
  max_iterations: 30000
output:
  directory: out/senb
  fields: {every: 5}
