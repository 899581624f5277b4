# Every material model, as bonded blocks in a row (bonds between blocks act as PMB bonds),
# stretched fast enough to yield, relax and break; jittered lattice and a pre-crack. The
# distributed runs must write bitwise what one process writes (tests/CMakeLists.txt,
# Mpi.SameAnswers.materials). MaterialInterface.TheMpiDeckHasEveryModel checks that every
# registered model appears here.
discretization: {spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.1, seed: 7}
blocks:
  - {name: ep, material: ep, shape: {box: {min: [0, 0, 0], max: [0.008, 0.006, 0.004]}}}
  - {name: ve, material: ve, shape: {box: {min: [0.008, 0, 0], max: [0.016, 0.006, 0.004]}}}
  - {name: mp, material: mp, shape: {box: {min: [0.016, 0, 0], max: [0.024, 0.006, 0.004]}}}
  - {name: lps, material: lps, shape: {box: {min: [0.024, 0, 0], max: [0.032, 0.006, 0.004]}}}
  - {name: co, material: co, shape: {box: {min: [0.032, 0, 0], max: [0.040, 0.006, 0.004]}}}
materials:
  ep: {model: elastic_plastic, density: 7800, youngs_modulus: 200.0e9, poissons_ratio: 0.3,
       yield_stress: 2.0e8, hardening_modulus: 2.0e9, failure: {critical_stretch: 8.0e-3}}
  ve: {model: viscoelastic, density: 7800, youngs_modulus: 200.0e9, poissons_ratio: 0.3,
       relaxation_fraction: 0.5, relaxation_time: 1.0e-6, failure: {critical_stretch: 8.0e-3}}
  mp: {model: pmb, density: 7800, youngs_modulus: 200.0e9, yield_stress: 2.0e8,
       damping_time: 2.0e-8, failure: {critical_stretch: 8.0e-3}}
  lps: {model: lps, density: 7800, youngs_modulus: 200.0e9, poissons_ratio: 0.3,
        failure: {critical_stretch: 8.0e-3}}
  co: {model: correspondence, density: 7800, youngs_modulus: 200.0e9, poissons_ratio: 0.3,
       classical: {model: j2_plastic, yield_stress: 2.0e8, hardening_modulus: 2.0e9},
       failure: {critical_stretch: 8.0e-3}}
precracks:
  - {rectangle: {corner: [0.004, 0.003, -1], edge1: [0.002, 0, 0], edge2: [0, 0, 3]}}
initial_conditions:
  - {block: ep, velocity: ["60 * (x - 0.016) / 0.016", "20 * (y - 0.003) / 0.003", 0]}
  - {block: ve, velocity: ["60 * (x - 0.016) / 0.016", "20 * (y - 0.003) / 0.003", 0]}
  - {block: mp, velocity: ["60 * (x - 0.016) / 0.016", "20 * (y - 0.003) / 0.003", 0]}
  - {block: lps, velocity: ["60 * (x - 0.016) / 0.016", "20 * (y - 0.003) / 0.003", 0]}
  - {block: co, velocity: ["60 * (x - 0.016) / 0.016", "20 * (y - 0.003) / 0.003", 0]}
solver: {final_time: 5.0e-6}
output: {fields: {every: 10}, history: {every: 5}}
