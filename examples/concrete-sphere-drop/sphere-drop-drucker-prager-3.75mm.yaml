# EMU's concrete sphere drop (Silling's seed; REFERENCE.md): a 15 cm concrete sphere striking a
# rigid plane at 32.4 m/s. Concrete: the BB_PD set of REFERENCE.md (rho 2400, E 30.5 GPa,
# nu 0.2, G_f 133 J/m^2) with the 48 MPa compressive strength of Hanchak's concrete
# (REFERENCE.md) and a friction angle of 37 degrees, whose confinement factor
# (1 + sin phi)/(1 - sin phi) = 4.0 is Richart, Brandtzaeg & Brown's (1928) 4.1. The model is the
# correspondence solid with Drucker-Prager plasticity (crushing under compression, no bond
# breaks from it) and bonds that break in tension at the critical stretch of G_f. The wall is
# the plane z = 0; the sphere starts 0.5 mm above it. A bond breaks when its stretch less the
# plastic stretch along it (the two ends' mean E_p) exceeds the critical stretch.
title: Concrete sphere drop (Drucker-Prager), 15 cm at 32.4 m/s, 3.75 mm
discretization: {spacing: 3.75e-3, horizon_factor: 3.015}
materials:
  concrete:
    model: correspondence
    density: 2400
    youngs_modulus: 30.5e9
    poissons_ratio: 0.2
    classical: {model: drucker_prager, compressive_strength: 48.0e6, friction_angle: 37, dilation_angle: 10}
    failure: {fracture_energy: 133}
blocks:
  - {name: sphere, material: concrete, shape: {sphere: {center: [0, 0, 0.0755], radius: 0.075}}}
initial_conditions:
  - {block: sphere, velocity: [0, 0, -32.4]}
walls:
  - {name: plate, point: [0, 0, 0], normal: [0, 0, 1], stiffness: 1.0e18}
solver: {final_time: 1.0e-3}
output:
  directory: out/concrete-sphere-drop-dp-3.75mm
  fields: {every: 100}
  history: {every: 10}
  fragments: {every: 100}
