# An ogive with a caliber-radius-head ratio below 0.5 (no tangent arc).
# expect: error
# where: 13 blocks[0].shape.ogive.caliber_radius_head
# says: expected a caliber-radius-head ratio >= 0.5
discretization:
  spacing: 1.0e-3
  horizon_factor: 3.015
blocks:
  - name: plate
    material: steel
    shape:
      ogive: {base: [0, 0, 0], axis: [0, 0, 1], radius: 0.005, length: 0.01,
              caliber_radius_head: 0.4}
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
    velocity: {x: "1"}
solver:
  type: explicit
  time_step: 1.0e-8
  steps: 5
output:
  directory: out-corpus
  fields: {every: 5}
  history: {every: 1}
