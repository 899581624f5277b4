# A Friedlander pulse on the top face of a jittered plate (pressure varying in x), and a
# uniform pressure on a notched block's whole surface: the facets are the whole body's on every
# rank count (the region setup finds them among each rank's near nodes), so every rank count
# applies the same forces.
discretization: {spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.1}
blocks:
  - {name: plate, material: m, shape: {box: {min: [0, 0, 0], max: [0.03, 0.02, 0.004]}}}
  - name: block
    material: m
    shape:
      difference:
        - {box: {min: [0, 0, 0.006], max: [0.012, 0.01, 0.014]}}
        - {box: {min: [0.004, 0, 0.009], max: [0.008, 0.01, 0.011]}}
materials:
  m: {model: pmb, density: 2440, youngs_modulus: 72.0e9, failure: {critical_stretch: 2.0e-3}}
interfaces:
  - {blocks: [plate, block], bonded: false}
node_sets:
  top: {block: plate, box: {min: [0, 0, 0.003], max: [0.03, 0.02, 0.004]}}
boundary_conditions:
  - {node_set: top, pressure: "friedlander(t - 2e-7, 2e8 * (1 + x / 0.03), 2e-6, 1)",
     facing: [0, 0, 1]}
  - {block: block, pressure: "5e7 * min(1, t / 1e-6)"}
solver: {final_time: 3.0e-6}
output: {fields: {every: 10}, history: {every: 5}}
