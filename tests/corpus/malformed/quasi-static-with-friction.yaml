# A wall with friction in a quasi-static run: friction needs velocities and a time step.
# expect: warning
# where: 24 walls[0]
# says: friction acts in explicit runs only
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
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
walls:
  - {name: floor, point: [0, 0, 0], normal: [0, 0, 1], stiffness: 1.0e18, friction: 0.3}
solver:
  type: quasi_static
  steps: 2
  method: relaxation
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
