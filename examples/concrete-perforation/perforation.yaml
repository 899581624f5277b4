# EMU's headline problem: an ogive-nosed steel projectile perforating a concrete slab, in the
# geometry of Hanchak et al. (1992; REFERENCE.md): 0.5 kg, 25.4 mm diameter, caliber-radius-head
# 3 (nose 42.12 mm, shank 102.66 mm), normal impact on the test's 610 x 610 x 178 mm slab.
# Concrete: the BB_PD set of REFERENCE.md (rho 2400, E 30.5 GPa, G_f 133 J/m^2) as PMB with the
# Silling-Askari compression-dependent critical stretch (alpha 0.5) and a statistical strength
# (Weibull 3). The projectile is rigid (its nodes at 2.5 mm), meeting the slab through node
# contact. The history's projectile_com_velocity_z and _acceleration_z give the residual
# velocity and the deceleration; sweep.sh runs several striking velocities.
title: Concrete perforation, Hanchak geometry, 500 m/s
discretization: {spacing: 7.5e-3, horizon_factor: 3.015}
materials:
  concrete: {model: pmb, density: 2400, youngs_modulus: 30.5e9, failure: {fracture_energy: 133, alpha: 0.5, weibull_modulus: 3, strength_seed: 1}}
  steel: {model: pmb, density: 7850, youngs_modulus: 200.0e9}
blocks:
  - {name: slab, material: concrete, shape: {box: {min: [-0.305, -0.305, 0], max: [0.305, 0.305, 0.178]}}}
  # The nose tip 25 mm above the slab (more than the slab's horizon: no bonds between them):
  # base at 0.178 + 0.025 + 0.14478 m, the nose pointing down.
  - name: projectile
    material: steel
    rigid: true
    spacing: 2.5e-3
    shape: {ogive: {base: [0, 0, 0.34778], axis: [0, 0, -1], radius: 0.0127, length: 0.10266, caliber_radius_head: 3}}
initial_conditions:
  - {block: projectile, velocity: [0, 0, -500]}
contact:
  form: peridigm
  radius: 4.0e-3
  spring_constant: 1.0e10
  search_radius: 6.0e-3
  search_every: 10
  pairs: [[slab, projectile]]
solver: {final_time: 1.0e-3}
output:
  directory: out/concrete-perforation
  fields: {every: 200}
  history: {every: 10}
  fragments: {every: 200}
