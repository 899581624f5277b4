# A concrete panel under an air blast on its front face (EMU's blast-on-a-panel problem):
# 600 x 600 x 100 mm, clamped by a frame of 2 cells (20 mm) along its four edges, a Friedlander
# pulse p(t) = friedlander(t, p_s, t_d, b) on the front (top, z = 0.1 m) face with p_s = 10 MPa,
# t_d = 0.5 ms, b = 1 (positive-phase impulse 0.3679 p_s t_d = 1.84 kPa s). Concrete: the BB_PD
# set of REFERENCE.md (rho 2400, E 30.5 GPa, G_f 133 J/m^2) as PMB with the Silling-Askari
# compression-dependent critical stretch (alpha 0.25) and a statistical strength (Weibull 3).
# The history records the mid-point deflection of the back face (centre_disp_z) and the
# fragments; the frames show damage and spall on the back face.
title: Blast on a concrete panel
discretization: {spacing: 1.0e-2, horizon_factor: 3.015}
blocks:
  - {name: panel, material: concrete, shape: {box: {min: [-0.3, -0.3, 0], max: [0.3, 0.3, 0.1]}}}
materials:
  concrete:
    model: pmb
    density: 2400
    youngs_modulus: 30.5e9
    failure: {fracture_energy: 133, alpha: 0.25, weibull_modulus: 3, strength_seed: 1}
node_sets:
  frame:
    difference:
      - {box: {min: [-0.3, -0.3, 0], max: [0.3, 0.3, 0.1]}}
      - {box: {min: [-0.28, -0.28, 0], max: [0.28, 0.28, 0.1]}}
  front: {box: {min: [-0.28, -0.28, 0.09], max: [0.28, 0.28, 0.1]}}
  centre: {box: {min: [-0.01, -0.01, 0], max: [0.01, 0.01, 0.01]}}
boundary_conditions:
  - {node_set: frame, displacement: [0, 0, 0]}
  - {node_set: front, pressure: "friedlander(t, 10.0e6, 0.5e-3, 1)", facing: [0, 0, 1]}
solver: {final_time: 2.0e-3}
output:
  directory: out/blast-panel
  fields: {every: 100}
  history: {every: 10}
  fragments: {every: 100}
