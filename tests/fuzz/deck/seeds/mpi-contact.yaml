# A ball into a notched plate with contact (ball-plate and the plate's self-contact): the
# contact search reaches nodes on other ranks.
discretization: {spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: plate, material: m, shape: {box: {min: [0, 0, 0], max: [0.016, 0.016, 0.004]}}}
  - {name: ball, material: m, shape: {sphere: {center: [0.008, 0.008, 0.0085], radius: 0.003}}}
materials:
  m: {model: pmb, density: 2000, youngs_modulus: 1.0e9, failure: {critical_stretch: 4.0e-3}}
precracks:
  - {rectangle: {corner: [0.008, -1, -1], edge1: [0, 1.006, 0], edge2: [0, 0, 3]}}
initial_conditions:
  - {block: ball, velocity: [0, 0, -150]}
contact:
  radius: 0.9e-3
  spring_constant: 1.0e9
  search_radius: 1.5e-3
  search_every: 5
  pairs: [[plate, ball], [plate, plate]]
solver: {final_time: 3.0e-5}
output: {fields: {every: 40}, history: {every: 10}}
