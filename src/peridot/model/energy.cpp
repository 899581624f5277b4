#include "peridot/model/energy.hpp"

#include <vector>

#include "peridot/parallel/reduce.hpp"

namespace peridot {

double kinetic_energy(const Model& m) {
  return deterministic_sum(m.num_nodes, [&](std::size_t i) {
    const double* v = &m.v[3 * i];
    return 0.5 * m.density[i] * m.volume[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  });
}
double strain_energy(const Model& m) {
  return deterministic_sum(m.num_nodes,
                           [&](std::size_t i) { return m.strain_energy_density[i] * m.volume[i]; });
}
double dissipated_energy(const Model& m) {
  // Broken bonds, plus what the materials' state counts as dissipated (plastic work, viscous
  // dissipation: model/state.hpp).
  std::vector<const double*> more;
  for (std::size_t k = 0; k < m.state.size(); ++k)
    if (m.state[k].field.dissipation) more.push_back(m.state[k].read());
  if (more.empty())
    return deterministic_sum(m.num_nodes,
                             [&](std::size_t i) { return m.dissipated[i] * m.volume[i]; });
  return deterministic_sum(m.num_nodes, [&](std::size_t i) {
    double d = m.dissipated[i];
    for (const double* p : more) d += p[i];
    return d * m.volume[i];
  });
}

}  // namespace peridot
