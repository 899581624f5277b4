# A notched bar pulled quasi-statically by Newton: bonds break between solves. NewtonKrylov.*
# runs it with method newton (Eigen's LDLT) on one process, and with newton_krylov on 1, 2 and 3
# ranks (and newton under mpirun, which is newton_krylov there), and compares the answers.
discretization: {spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: bar, material: m, shape: {box: {min: [0, 0, 0], max: [0.02, 0.008, 0.003]}}}
materials:
  m: {model: pmb, density: 1200, youngs_modulus: 3.0e9, failure: {critical_stretch: 4.0e-3}}
precracks:
  - {rectangle: {corner: [0.0095, -1, -1], edge1: [0, 1.004, 0], edge2: [0, 0, 3]}}
node_sets:
  left: {block: bar, box: {min: [0, 0, 0], max: [0.0025, 0.008, 0.003]}}
  right: {block: bar, box: {min: [0.0175, 0, 0], max: [0.02, 0.008, 0.003]}}
boundary_conditions:
  - {node_set: left, displacement: [0, 0, 0]}
  - {node_set: right, displacement: {x: "1.2e-4 * t", y: "0", z: "0"}}
solver: {type: quasi_static, steps: 4, final_time: 1, method: newton, tolerance: 1.0e-9}
output: {fields: {every: 1}, history: {every: 1}}
