, max: [0.01, 0.01, 0.002]}}
materials:
  steel:
   urns NaN at load step 2: ’ž’šd, not a 'relative residual 0'.
# expect: error
# where: 23 boundary_conditions[0].displacement.x
#aterials:
  steel:
    model: pmb
    density: 8000
    youngs_modulus: 191.0e9
    failure: {critical_stretãh: 0.01}
node_sets:
  left: {block: plate, box: {min: [0, 0, 0], max: [0.001 sjys: gives NaN at step 2
# command: run
discretization:
  spacing: 1ÿÿÿÿÿÿÿÿÿÿÿÿÿÿ.0e-3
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
    displacement: {x: "t > 0.5 ? sqrt(-t) : 1e-6 * t"}
solver:
  type: quasi_static
  steps: 3
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
