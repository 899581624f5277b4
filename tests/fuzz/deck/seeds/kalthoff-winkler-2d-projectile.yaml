# Kalthoff-Winkler plate, 2D plane stress PMB, struck by a projectile through contact instead
# of a prescribed edge velocity. The plate is that of kalthoff-winkler-2d.yaml (100 mm deep,
# 200 mm along the struck edge, notches 75 mm from the side edges). The projectile is elastic
# steel like the plate, 100 mm long and 48 mm wide (between the notches), at 32 m/s: a 9 mm
# slice of the experiment's cylinder, so the impact drives the struck edge at half the
# projectile's speed while the pulse lasts (2L/c, about 39 us). It starts 1 mm from the plate's
# first nodes, with no bond to the plate. For the 0.5 mm and 0.25 mm runs change spacing to
# 0.5e-3 or 0.25e-3 and the contact radius and spring constant to 0.45e-3, 1.0e11 or
# 0.225e-3, 0.5e11 (R_c = 0.9 spacings; k halved with the spacing keeps the contact's
# stiffness against the bonds'). Lengths in m.
title: Kalthoff-Winkler plate, 2D plane stress PMB, elastic steel projectile, 1 mm spacing
discretization: {dimension: 2, thickness: 0.009, spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: plate, material: steel, shape: {rectangle: {min: [0, -0.05], max: [0.1, 0.15]}}}
  - name: projectile
    material: projectile_steel
    shape: {rectangle: {min: [-0.1, 0.026], max: [0.0, 0.074]}}
materials:
  steel:
    model: pmb
    density: 8000
    youngs_modulus: 191.0e9
    failure: {fracture_energy: 22170}
  projectile_steel: {model: pmb, density: 8000, youngs_modulus: 191.0e9}   # no failure
interfaces: [{blocks: [plate, projectile], bonded: false}]
precracks:   # the two notches, 50 mm long, 25 mm either side of the centre line
  - segment: {start: [-0.001, 0.025], end: [0.05, 0.025]}
  - segment: {start: [-0.001, 0.075], end: [0.05, 0.075]}
initial_conditions:
  - {block: projectile, velocity: [32, 0, 0]}
contact: {form: peridigm, radius: 0.9e-3, spring_constant: 2.0e11, pairs: [[plate, projectile]]}
solver: {type: explicit, final_time: 1.2e-4, safety_factor: 0.8}
output:
  directory: out/kalthoff-winkler-2d-projectile
  fields: {every: 50}
  history: {every: 10}
