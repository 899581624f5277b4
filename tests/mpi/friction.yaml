# Coulomb friction across ranks: a ball striking a notched plate obliquely (node contact with a
# pair's own friction coefficient, and the section's for the plate's self-contact), an indenter
# with friction pushed into the plate, and a rigid cube striking a wall with friction while it
# slides and spins. The partners' velocities come from other ranks.
discretization: {spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: plate, material: m, shape: {box: {min: [0, 0, 0], max: [0.016, 0.016, 0.004]}}}
  - {name: ball, material: m, shape: {sphere: {center: [0.008, 0.008, 0.0085], radius: 0.003}}}
  - {name: cube, material: m, rigid: true,
     shape: {box: {min: [0.03, 0, 0.0085], max: [0.036, 0.006, 0.0145]}}}
materials:
  m: {model: pmb, density: 2000, youngs_modulus: 1.0e9, failure: {critical_stretch: 4.0e-3}}
precracks:
  - {rectangle: {corner: [0.008, -1, -1], edge1: [0, 1.006, 0], edge2: [0, 0, 3]}}
initial_conditions:
  - {block: ball, velocity: [60, 20, -150]}
  - {block: cube, velocity: ["20", "0", "-40 - 2000 * (x - 0.033)"]}
contact:
  radius: 0.9e-3
  spring_constant: 1.0e9
  search_radius: 1.5e-3
  search_every: 5
  friction: 0.2
  pairs: [{blocks: [plate, ball], friction: 0.5}, [plate, plate]]
indenters:
  - {name: tip, center: [0.004, 0.004, "0.0065 - 20 * t"], radius: 3.0e-3, stiffness: 1.0e17,
     friction: 0.3, blocks: [plate]}
walls:
  - {name: floor, point: [0, 0, 0.008], normal: [0, 0, 1], stiffness: 1.0e17, friction: 0.4,
     blocks: [cube]}
solver: {final_time: 3.0e-5}
output: {fields: {every: 40}, history: {every: 10}}
