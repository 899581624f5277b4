# Dynamic crack branching in soda-lime glass (Ha & Bobaru 2010; shared/REFERENCE.md), 3D thin
# plate: 100 x 40 x 2 mm with a 50 mm through-thickness pre-crack from the left edge along its
# mid-line, pulled by a traction of 2 MPa on its long faces from t = 0. PMB (nu = 1/4),
# delta = 1 mm, delta/dx = 3 (6 layers through the thickness). Lengths in m.
title: Glass plate, crack branching, 3D thin plate PMB
discretization:
  spacing: 0.33333333e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: glass
    shape: {box: {min: [0, -0.02, 0], max: [0.1, 0.02, 0.002]}}
materials:
  glass:
    model: pmb
    density: 2440
    youngs_modulus: 72.0e9
    failure: {fracture_energy: 3.8}
precracks:
  - rectangle: {corner: [-0.001, 0, -1], edge1: [0.051, 0, 0], edge2: [0, 0, 3]}
node_sets:
  # The traction acts on the outer 1 mm (three layers of nodes) as a body force sigma / 1 mm;
  # the bonds there do not fail.
  top: {box: {min: [-1, 0.019, -1], max: [1, 1, 1]}}
  bottom: {box: {min: [-1, -1, -1], max: [1, -0.019, 1]}}
no_fail: [top, bottom]
boundary_conditions:
  - {node_set: top, body_force: [0, "2.0e6 / 1.0e-3", 0]}
  - {node_set: bottom, body_force: [0, "-2.0e6 / 1.0e-3", 0]}
solver: {type: explicit, final_time: 46.0e-6, safety_factor: 0.8}
output:
  directory: out/glass-3d
  fields: {every: 25}
  history: {every: 5}
