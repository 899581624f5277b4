# The ParaView check's run (tests/paraview/check_outputs.sh): a pre-cracked plate pulled apart,
# so that every kind of point array is written (vectors, scalars, integers, fragment labels with
# dust at -1), on one rank and on three, as VTU frames and as Exodus files.
discretization: {spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.1, seed: 3}
blocks:
  - {name: plate, material: m, shape: {box: {min: [0, 0, 0], max: [0.03, 0.02, 0.004]}}}
materials:
  m: {model: pmb, density: 2200, youngs_modulus: 1.0e10, failure: {critical_stretch: 1.5e-3}}
precracks:
  - {rectangle: {corner: [0, 0.01, -1], edge1: [0.012, 0, 0], edge2: [0, 0, 3]}}
initial_conditions:
  - {block: plate, velocity: [0, "1.5e3*(y-0.01)", 0]}
solver: {final_time: 2.0e-5}
output: {format: [vtu, exodus], fields: {every: 10}, history: {every: 5},
         fragments: {every: 10}}
