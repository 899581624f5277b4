title: Taylor impact, copper rod on a rigid wall, correspondence (J2 plasticity)
# The Wilkins-Guinan copper cylinder as the finite-element literature uses it (README.md):
# L0 = 32.4 mm, r0 = 3.2 mm, 227 m/s onto a rigid frictionless wall; E = 117 GPa, nu = 0.35,
# rho = 8930 kg/m3, Y = 400 MPa, linear hardening H = 100 MPa; 80 us.
discretization: {spacing: 0.4e-3, horizon_factor: 3.015}
blocks:
  - {name: rod, material: copper,
     shape: {cylinder: {base: [0, 0, 0], axis: [0, 0, 1], radius: 3.2e-3, length: 32.4e-3}}}
materials:
  copper: {model: correspondence, density: 8930, youngs_modulus: 117.0e9, poissons_ratio: 0.35,
           classical: {model: j2_plastic, yield_stress: 400.0e6, hardening_modulus: 100.0e6}}
initial_conditions:
  - {block: rod, velocity: [0, 0, -227]}
walls:
  - {name: wall, point: [0, 0, 0], normal: [0, 0, 1], stiffness: 1.0e22}
solver: {final_time: 80.0e-6}
output: {directory: out/taylor-corr, fields: {every: 100}, history: {every: 10}}
