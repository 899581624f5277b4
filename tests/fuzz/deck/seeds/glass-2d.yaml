# Dynamic crack branching in soda-lime glass (Ha & Bobaru 2010; shared/REFERENCE.md): a
# 100 x 40 mm plate with a 50 mm pre-crack from the left edge along its mid-line, pulled by a
# traction of 2 MPa on its long edges from t = 0. Bond-based PMB, 2D plane stress (nu = 1/3),
# delta = 1 mm, delta/dx = 4. Lengths in m.
title: Glass plate, crack branching, 2D plane stress PMB
discretization:
  dimension: 2
  thickness: 1.0e-3
  spacing: 0.25e-3
  horizon_factor: 4.015
blocks:
  - name: plate
    material: glass
    shape: {rectangle: {min: [0, -0.02], max: [0.1, 0.02]}}
materials:
  glass:
    model: pmb
    density: 2440
    youngs_modulus: 72.0e9
    failure: {fracture_energy: 3.8}
precracks:
  - segment: {start: [-0.001, 0], end: [0.05, 0]}
node_sets:
  # The traction acts on the outer 1 mm (four rows of nodes) as a body force sigma / 1 mm;
  # the bonds there do not fail, so that the load is not torn off the plate.
  top: {rectangle: {min: [-1, 0.019], max: [1, 1]}}
  bottom: {rectangle: {min: [-1, -1], max: [1, -0.019]}}
no_fail: [top, bottom]
boundary_conditions:
  - {node_set: top, body_force: [0, "2.0e6 / 1.0e-3", 0]}
  - {node_set: bottom, body_force: [0, "-2.0e6 / 1.0e-3", 0]}
solver: {type: explicit, final_time: 46.0e-6, safety_factor: 0.8}
output:
  directory: out/glass-2d
  fields: {every: 25}
  history: {every: 5}
