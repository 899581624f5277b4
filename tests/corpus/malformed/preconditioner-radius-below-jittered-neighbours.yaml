# With jitter 0.2 a nearest neighbour lies up to 1 + 2 sqrt(3) 0.2 = 1.69 spacings away: 1.5 would drop some.
# expect: error
# where: 28 solver.preconditioner_radius
# says: at discretization.jitter 0.2
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
  jitter: 0.2
blocks:
  - name: plate
    material: steel
    shape: {box: {min: [0, 0, 0], max: [0.01, 0.01, 0.002]}}
materials:
  steel:
    model: pmb
    density: 8000
    youngs_modulus: 191.0e9
    failure: {critical_stretch: 0.01}
node_sets:
  left: {block: plate, box: {min: [0, 0, 0], max: [0.001, 0.01, 0.002]}}
boundary_conditions:
  - node_set: left
    displacement: {x: "1e-6 * t"}
solver:
  type: quasi_static
  steps: 2
  method: newton_krylov
  preconditioner_radius: 1.5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
