# A quadratic tet (C3D10): refused by name, not dropped.
# expect: error
# where: 8 blocks[0].nodes.mesh
# file: mesh-inp-quadratic.inp
# says: type 'C3D10'
# says: only linear solids
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    nodes: {mesh: mesh-inp-quadratic.inp}
materials:
  steel:
    model: pmb
    density: 8000
    youngs_modulus: 191.0e9
    failure: {critical_stretch: 0.01}
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
