# Flaws in rock under uniaxial tension (after Zhou, Gu & Wang 2015; shared/REFERENCE.md):
# a 2D plane-stress bond-based specimen 50 x 100 mm with two coplanar flaws, 10 mm long, inclined
# 30 degrees, 10 mm ligament, pulled along y by its ends at a ramped velocity. Rock-like material
# (E = 15 GPa, rho = 2500, G0 = 40 J/m^2). Cracks start at the flaw tips, turn normal to the load,
# bifurcate and join the flaws. Lengths in m.
title: Rock flaws in uniaxial tension, coplanar
discretization:
  dimension: 2
  thickness: 1.0e-3
  spacing: 0.5e-3
  horizon_factor: 3.015
blocks:
  - name: rock
    material: rock
    shape: {rectangle: {min: [-0.025, -0.05], max: [0.025, 0.05]}}
materials:
  rock:
    model: pmb
    density: 2500
    youngs_modulus: 15.0e9
    failure: {fracture_energy: 40}   # s0 = sqrt(4 pi G0 / (9 E delta)) = 1.57e-3
precracks:
  - segment: {start: [-0.0129904, -0.0075], end: [-0.00433013, -0.0025]}
  - segment: {start: [0.00433013, 0.0025], end: [0.0129904, 0.0075]}
node_sets:
  # The grips: the outer 1.5 mm (three rows) at each end, moved at +-0.1 m/s after a 50 us
  # ramp; their bonds do not fail.
  top: {rectangle: {min: [-1, 0.0485], max: [1, 1]}}
  bottom: {rectangle: {min: [-1, -1], max: [1, -0.0485]}}
no_fail: [top, bottom]
boundary_conditions:
  - {node_set: top, velocity: {y: "0.1 * min(t / 50e-6, 1)"}}
  - {node_set: bottom, velocity: {y: "-0.1 * min(t / 50e-6, 1)"}}
solver: {type: explicit, final_time: 700.0e-6, safety_factor: 0.8}
output:
  directory: out/rock-flaws-coplanar
  fields: {every: 200}
  history: {every: 20}
