# An indenter pushed into a PMB plate and a rigid cube that bounces off a wall: surface
# forces, rigid-body reductions and the history's motion columns across ranks.
discretization: {spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: plate, material: m, shape: {box: {min: [0, 0, 0], max: [0.016, 0.016, 0.004]}}}
  - {name: cube, material: m, rigid: true,
     shape: {box: {min: [0.03, 0, 0.01], max: [0.036, 0.006, 0.016]}}}
materials:
  m: {model: pmb, density: 2000, youngs_modulus: 1.0e9, failure: {critical_stretch: 5.0e-3}}
initial_conditions:
  - {block: cube, velocity: ["0", "0", "-40 - 2000 * (x - 0.033)"]}
indenters:
  - {name: tip, center: [0.008, 0.008, "0.0065 - 20 * t"], radius: 3.0e-3, stiffness: 1.0e17,
     blocks: [plate]}
walls:
  - {name: floor, point: [0, 0, 0.008], normal: [0, 0, 1], stiffness: 1.0e17, blocks: [cube]}
solver: {final_time: 8.0e-5}
output: {fields: {every: 100}, history: {every: 20}}
