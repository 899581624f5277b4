# An Abaqus input file of parts and assemblies: refused, with how to write a flat one.
# expect: error
# where: 3 blocks[0].nodes.mesh
# file: mesh-inp-part.inp
# says: *PART is not read
# says: Do not use parts and assemblies
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    nodes: {mesh: mesh-inp-part.inp}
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
