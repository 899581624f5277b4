# A clamped square steel plate under a uniform pressure on its top face, quasi-static.
# Span a = 60 mm, thickness h = 6 mm (6 layers of 1 mm cells, a/h = 10), clamped by a frame of
# 2 cells held at zero displacement. p = 1.411 MPa makes the thin-plate deflection
# w0 = 0.00126 p a^4 / D = 6.0 um = h/1000 (D = E h^3 / (12 (1 - nu^2)), nu = 1/4 for PMB).
# The history column centre_disp_z is the mean deflection of the 2 x 2 central columns.
discretization: {spacing: 1.0e-3, horizon_factor: 1.515, surface_correction: true}
blocks:
  - {name: plate, material: steel, shape: {box: {min: [-0.002, -0.002, 0], max: [0.062, 0.062, 0.006]}}}
materials:
  steel: {model: pmb, density: 8000, youngs_modulus: 200.0e9}
node_sets:
  frame:
    difference:
      - {box: {min: [-0.002, -0.002, 0], max: [0.062, 0.062, 0.006]}}
      - {box: {min: [0, 0, 0], max: [0.06, 0.06, 0.006]}}
  top: {box: {min: [0, 0, 0.005], max: [0.06, 0.06, 0.006]}}
  centre: {box: {min: [0.029, 0.029, 0], max: [0.031, 0.031, 0.006]}}
boundary_conditions:
  - {node_set: frame, displacement: [0, 0, 0]}
  - {node_set: top, pressure: "1.4109347e6 * t", facing: [0, 0, 1]}
solver: {type: quasi_static, steps: 1, method: newton, tolerance: 1.0e-8}
output: {directory: out/clamped-plate-6, fields: {every: 1}}
