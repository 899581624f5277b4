#include "peridot/loading/loads.hpp"

#include <cmath>
#include <limits>

namespace peridot {

void Loads::finalize(const Model& m) {
  cached_.assign(dofs.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < dofs.size(); ++k) {
    const Prescription& r = rules[dofs[k].rule];
    if (r.expr.uses_time()) continue;
    const std::size_t i = dofs[k].node;
    cached_[k] = r.expr.checked(m.x[3 * i], m.x[3 * i + 1], m.x[3 * i + 2], 0.0, m.id[i]);
  }
}

double Loads::prescribed_value(const Model& m, std::size_t k, double t) const {
  if (!std::isnan(cached_[k])) return cached_[k];
  const Prescription& r = rules[dofs[k].rule];
  const std::size_t i = dofs[k].node;
  return r.expr.checked(m.x[3 * i], m.x[3 * i + 1], m.x[3 * i + 2], t, m.id[i]);
}

void Loads::body_force(const Model& m, double t, std::vector<double>& b) const {
  if (!has_body_force()) return;
  b.assign(3 * m.num_nodes, 0.0);
  for (const BodyForceTerm& term : body_forces) {
    if (!term.expr.uses_space()) {
      if (term.nodes.empty()) continue;
      const std::uint32_t first = term.nodes.front();
      const double value =
          term.expr.checked(m.x[3 * first], m.x[3 * first + 1], m.x[3 * first + 2], t, m.id[first]);
      for (std::uint32_t i : term.nodes) b[3 * i + term.component] += value;
      continue;
    }
    for (std::uint32_t i : term.nodes)
      b[3 * i + term.component] +=
          term.expr.checked(m.x[3 * i], m.x[3 * i + 1], m.x[3 * i + 2], t, m.id[i]);
  }
  for (const PressureTerm& term : pressures) {
    const bool uniform = !term.expr.uses_space();
    double p = 0;
    for (std::size_t k = 0; k < term.nodes.size(); ++k) {
      const std::uint32_t i = term.nodes[k];
      if (!uniform || k == 0)
        p = term.expr.checked(m.x[3 * i], m.x[3 * i + 1], m.x[3 * i + 2], t, m.id[i]);
      for (int c = 0; c < 3; ++c) b[3 * i + c] -= p * term.w[3 * k + c];
    }
  }
}

}  // namespace peridot

namespace peridot {

void Loads::temperature_change(const Model& m, double t, std::vector<double>& dT) const {
  if (temperature.empty()) return;
  dT.assign(m.num_local(), 0.0);  // ghosts' values come by the exchange
  for (const TemperatureTerm& term : temperature)
    for (std::uint32_t i : term.nodes)
      dT[i] = term.expr.checked(m.x[3 * i], m.x[3 * i + 1], m.x[3 * i + 2], t, m.id[i]);
}

bool Loads::temperature_varies() const {
  for (const auto& term : temperature)
    if (term.expr.uses_time()) return true;
  return false;
}

}  // namespace peridot
