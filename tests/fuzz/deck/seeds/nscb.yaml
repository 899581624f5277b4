# Notched semi-circular bend (NSCB) test of a rock, 2D plane stress, bond-based (PMB), as in
# the rock-flaw study of Zhou, Gu & Wang (2015): s0 = sqrt(4 pi G0 / (9 E delta)).
# Half disk R = 25 mm (flat edge on y = 0), thickness 10 mm, a straight notch 5 mm long up
# from the centre of the flat edge, supports at x = +-15 mm (s/R = 0.6), the load applied
# at the top of the arc, under displacement control over 60 load steps.
# Granite-like: E = 50 GPa (nu = 1/3, fixed by the model), G0 = 50 J/m^2.
title: rock NSCB, 2D plane stress PMB, R = 25 mm, a = 5 mm
discretization:
  dimension: 2
  thickness: 0.01
  spacing: 5.0e-4
  horizon_factor: 3.015
blocks:   # bonds may break in the ligament above the notch (and on its edges); the pins sit
          # in the elastic rest, so that the loading points do not crush
  - name: ligament
    material: rock
    shape: {rectangle: {min: [-0.005, 0], max: [0.005, 0.022]}}
  - name: disk
    material: rock_elastic
    shape:
      difference:
        - half_disk: {center: [0, 0], radius: 0.025, normal: [0, 1]}
        - rectangle: {min: [-0.005, 0], max: [0.005, 0.022]}
materials:
  rock:
    model: pmb
    density: 2650
    youngs_modulus: 50.0e9
    failure: {fracture_energy: 50}
  rock_elastic:
    model: pmb
    density: 2650
    youngs_modulus: 50.0e9
precracks:
  - segment: {start: [0, -0.001], end: [0, 0.005]}
node_sets:
  support_left:  {block: disk, rectangle: {min: [-0.01575, 0], max: [-0.01425, 0.0006]}}
  support_right: {block: disk, rectangle: {min: [0.01425, 0], max: [0.01575, 0.0006]}}
  load_pin:      {block: disk, rectangle: {min: [-0.00075, 0.0243], max: [0.00075, 0.025]}}
boundary_conditions:
  - {node_set: support_left, displacement: {x: 0, y: 0}}
  - {node_set: support_right, displacement: {y: 0}}
  - {node_set: load_pin, displacement: {y: "-3.0e-5 * t"}}
solver:
  type: quasi_static
  steps: 60
  method: newton
  tolerance: 1.0e-6
  on_failure: continue
output:
  directory: out/nscb
  fields: {every: 5}
