# The correspondence model in a distributed run: J2 plasticity (per-node history), Peridigm's
# hourglass control (its per-node H exchanged too; Silling's control is in materials.yaml), bond
# failure at a pre-crack tip, jitter, and a PMB block bonded to it (the PMB springs between
# blocks); the per-node tensors are exchanged between the passes.
discretization: {spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.1}
blocks:
  - {name: plate, material: metal, shape: {box: {min: [0, 0, 0], max: [0.02, 0.012, 0.004]}}}
  - {name: tab, material: glass, shape: {box: {min: [0.02, 0, 0], max: [0.025, 0.012, 0.004]}}}
materials:
  metal: {model: correspondence, density: 7800, youngs_modulus: 200.0e9, poissons_ratio: 0.3,
          classical: {model: j2_plastic, yield_stress: 3.0e8, hardening_modulus: 2.0e9},
          zero_energy_control: {form: peridigm, coefficient: 50}, failure: {critical_stretch: 0.01}}
  glass: {model: pmb, density: 2440, youngs_modulus: 72.0e9, failure: {critical_stretch: 0.004}}
precracks:
  - {rectangle: {corner: [0, 0.006, -1], edge1: [0.008, 0, 0], edge2: [0, 0, 3]}}
initial_conditions:
  - {block: plate, velocity: [0, "6e3*(y-0.006)", 0]}
solver: {final_time: 3.0e-6}
output: {fields: {every: 10}, history: {every: 5}}
