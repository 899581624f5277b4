# A coordinate that is a word in an Abaqus mesh.
# expect: error
# where: 3 blocks[0].nodes.mesh
# file: mesh-inp-word.inp
# says: 'zero' is not a finite number
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    nodes: {mesh: mesh-inp-word.inp}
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
