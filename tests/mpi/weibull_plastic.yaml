# weibull.yaml's plate with EMU's micro-plastic bonds (yield_stress: s_Y = 1.0e-3, below the
# critical stretch): each node's own s0, drawn from its serial index, the bonds' plastic
# stretch and the fragments they break into must be the same on any number of ranks (and on
# restart, with the plastic stretch and the per-node s0 kept).
discretization: {spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: plate, material: m, shape: {box: {min: [0, 0, 0], max: [0.03, 0.02, 0.004]}}}
materials:
  m: {model: pmb, density: 2200, youngs_modulus: 1.0e10, yield_stress: 1.8e7,
      failure: {critical_stretch: 1.5e-3, weibull_modulus: 3, strength_seed: 5}}
initial_conditions:
  - {block: plate, velocity: ["1.0e3*(x-0.015)", 0, 0]}
solver: {final_time: 2.0e-5}
output: {fields: {every: 10}, history: {every: 5}, fragments: {every: 5}}
