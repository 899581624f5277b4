# Centre-cracked PMB plate loaded until its crack grows (tests/physics/test_jintegral.cpp,
# docs/validation.md): the plate, crack and grips of ccp.yaml (W = 81 mm, H = 160 mm,
# 2a = 41 mm, thickness 1 mm), dx = 0.75 mm, delta = 3.015 dx, bond-based PMB in plane stress
# (nu = 1/3), E = 3 GPa, G0 = 300 J/m^2 (critical stretch sqrt(4 pi G0 / (9 E delta))).
# Overlap partial volumes: the plate's modulus is then within 1% of E (linear: -15%, none: +4%,
# measured on the uncracked plate). The grips move +-(98 + 10 t) um over 10 Newton load steps
# (1 um each, 2% of the load), bonds breaking between solves: the crack starts to grow within
# the ramp.
title: centre-cracked plate, PMB, crack growth
discretization:
  dimension: 2
  thickness: 1.0e-3
  plane: stress
  spacing: 7.5e-4
  horizon_factor: 3.015
  partial_volume: overlap
blocks:
  - name: plate
    material: plate
    shape: {rectangle: {min: [-0.0405, -0.08], max: [0.0405, 0.08]}}
materials:
  plate:
    model: pmb
    density: 1180
    youngs_modulus: 3.0e9
    failure: {fracture_energy: 300}
precracks:
  - segment: {start: [-0.0205, 0], end: [0.0205, 0]}
node_sets:
  top:        {block: plate, rectangle: {min: [-0.041, 0.0785], max: [0.041, 0.081]}}
  bottom:     {block: plate, rectangle: {min: [-0.041, -0.081], max: [0.041, -0.0785]}}
  top_mid:    {block: plate, rectangle: {min: [-0.0005, 0.0785], max: [0.0005, 0.081]}}
  bottom_mid: {block: plate, rectangle: {min: [-0.0005, -0.081], max: [0.0005, -0.0785]}}
boundary_conditions:
  - {node_set: top, displacement: {y: "9.8e-5 + 1.0e-5 * t"}}
  - {node_set: bottom, displacement: {y: "-9.8e-5 - 1.0e-5 * t"}}
  - {node_set: top_mid, displacement: {x: 0}}
  - {node_set: bottom_mid, displacement: {x: 0}}
solver:
  type: quasi_static
  steps: 10
  method: newton
  tolerance: 1.0e-8
  on_failure: continue
output:
  directory: out/pmb-growth
  fields: {every: 1}
