# A node set's mesh set that the mesh does not have.
# expect: error
# where: 21 node_sets.top.mesh_set
# says: no set named 'TIPS'
# says: did you mean 'TIP'
# says: their sets: PLATE, TIP
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    nodes: {mesh: mesh-tets.inp}
materials:
  steel:
    model: pmb
    density: 8000
    youngs_modulus: 191.0e9
    failure: {critical_stretch: 0.01}
node_sets:
  top: {mesh_set: TIPS}
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
