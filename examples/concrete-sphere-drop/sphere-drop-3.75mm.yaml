# EMU's concrete sphere drop (Silling's seed; REFERENCE.md): a 15 cm concrete sphere striking a
# rigid plane at 32.4 m/s. Concrete: the BB_PD set of REFERENCE.md (rho 2400, E 30.5 GPa,
# G_f 133 J/m^2; PMB fixes nu at 1/4, so K = 2E/3 = 20.3 GPa) with the 48 MPa compressive
# strength of Hanchak's concrete (REFERENCE.md) as the yield stress of EMU's micro-plastic bonds.
# Their yield stretch s_Y (8.6e-4) is above the critical stretch of G_f (5.7e-4 at this
# horizon), so a bond is brittle in tension and flows at s_Y in compression: the contact crushes
# and dissipates, and tension cracks split the sphere. Each node's critical stretch is scattered
# (Weibull modulus 5, a coefficient of variation of 0.23 on the bonds: chosen, not measured).
# Self-contact with EMU's and LAMMPS PERI's short-range force (LAMMPS's R_c = 1.35 dx, its k the
# bulk modulus, acting on bonded pairs too) keeps crushed and broken material from passing
# through itself. The nodes are jittered (up to 0.2 dx per component), so that cracks need not
# follow the lattice's planes. The wall is the plane z = 0; the sphere starts 0.5 mm above it.
title: Concrete sphere drop, 15 cm at 32.4 m/s, micro-plastic PMB, 3.75 mm
discretization: {spacing: 3.75e-3, horizon_factor: 3.015, jitter: 0.2}
materials:
  concrete:
    model: pmb
    density: 2400
    youngs_modulus: 30.5e9
    yield_stress: 48.0e6
    failure: {fracture_energy: 133, weibull_modulus: 5}
blocks:
  - {name: sphere, material: concrete, shape: {sphere: {center: [0, 0, 0.0755], radius: 0.075}}}
initial_conditions:
  - {block: sphere, velocity: [0, 0, -32.4]}
walls:
  - {name: plate, point: [0, 0, 0], normal: [0, 0, 1], stiffness: 1.0e18}
contact: {form: pmb, radius: 5.0625e-3, spring_constant: 20.33e9, pairs: [[sphere, sphere]], bonded: true}
solver: {final_time: 1.0e-3}
output:
  directory: out/concrete-sphere-drop-3.75mm
  fields: {every: 100}
  history: {every: 10}
  fragments: {every: 100}
