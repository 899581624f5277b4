#include "peridot/run/divergence.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/problem/problem.hpp"

namespace peridot {

namespace {
bool finite3(const std::vector<double>& a, std::size_t i) {
  return std::isfinite(a[3 * i]) && std::isfinite(a[3 * i + 1]) && std::isfinite(a[3 * i + 2]);
}
}  // namespace

std::optional<NonFiniteNode> first_non_finite(const Model& m, bool with_velocity) {
  // This rank's first bad node by global id (a rare path: one scan of the owned nodes).
  constexpr double kNone = std::numeric_limits<double>::infinity();
  double best = kNone;
  std::size_t at = 0;
  int what = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    int w = 0;
    if (!finite3(m.u, i))
      w = 1;
    else if (with_velocity && !finite3(m.v, i))
      w = 2;
    else if (!finite3(m.f, i))
      w = 3;
    if (w && static_cast<double>(m.id[i]) < best) {
      best = static_cast<double>(m.id[i]);  // ids are below 2^53: exact
      at = i;
      what = w;
    }
  }
  const double first = par::min(best);
  if (first == kNone) return std::nullopt;
  // The owner tells the others: an element-wise max where every other rank gives -inf.
  const double lo = -std::numeric_limits<double>::infinity();
  std::vector<double> d(5, lo);
  if (best == first) {
    d = {m.x[3 * at], m.x[3 * at + 1], m.x[3 * at + 2], static_cast<double>(m.block[at]),
         static_cast<double>(what)};
  }
  d = par::max(std::move(d));
  NonFiniteNode n;
  n.id = static_cast<std::int64_t>(first);
  n.position = {d[0], d[1], d[2]};
  n.block = static_cast<std::size_t>(d[3]);
  const char* names[] = {"", "displacement", "velocity", "force_density"};
  n.quantity = names[static_cast<int>(d[4])];
  return n;
}

std::vector<std::string> likely_causes(const Problem& p, const config::Config& cfg) {
  std::vector<std::string> out;
  if (cfg.solver.type != "quasi_static" && p.time_step > p.stable_time_step)
    out.push_back(fmt::format(
        "the time step {:.4g} s is {:.4g} times the stable time step {:.4g} s "
        "(solver.allow_unstable_time_step lets it run): lower time_step, or leave it out",
        p.time_step, p.time_step / p.stable_time_step, p.stable_time_step));
  if (p.contact && std::isfinite(p.contact_time_step)) {
    if (p.contact_time_step < p.bond_time_step)
      out.push_back(fmt::format(
          "the contact stiffness (contact.spring_constant {:.4g} Pa) sets the stable time step "
          "({:.4g} s, the bonds' is {:.4g} s): a softer contact allows a longer step",
          cfg.contact.spring_constant, p.contact_time_step, p.bond_time_step));
    else
      out.push_back(fmt::format(
          "contact: nodes pushed closer than the contact radius in one step meet a force that "
          "grows as they approach (contact.spring_constant {:.4g} Pa); a stiffer contact or "
          "faster impact needs a shorter time step",
          cfg.contact.spring_constant));
  }
  if (out.empty() && cfg.solver.type == "quasi_static")
    out.push_back(
        "an equilibrium that does not exist or that the solver cannot reach: look at the loads "
        "(a body force or prescribed displacement of far more than the material can take, a "
        "body that no displacement holds in place) and the materials' parameters near the "
        "node");
  else if (out.empty())
    out.push_back(fmt::format(
        "the time step {:.4g} s is within the stable bound {:.4g} s: look at the loads (a "
        "prescribed motion or body force that grows without bound) and the materials' "
        "parameters near the node",
        p.time_step, p.stable_time_step));
  return out;
}

std::string divergence_message(const NonFiniteNode& n, const Problem& p, const config::Config& cfg,
                               long step, double time, const char* time_unit) {
  std::string causes;
  for (const auto& c : likely_causes(p, cfg)) causes += (causes.empty() ? "" : "; ") + c;
  return fmt::format(
      "the run diverged at step {} ({} = {:.6g}{}): node {} of block '{}' at ({:.6g}, {:.6g}, "
      "{:.6g}) m has a non-finite {}; likely causes: {}",
      step, *time_unit ? "t" : "load parameter t", time,
      *time_unit ? std::string(" ") + time_unit : "", n.id, p.model.blocks[n.block].name,
      n.position.x, n.position.y, n.position.z, n.quantity, causes);
}

nlohmann::ordered_json divergence_record(const std::optional<NonFiniteNode>& n, const Problem& p,
                                         const config::Config& cfg, long step, double time,
                                         long last_finite_frame) {
  nlohmann::ordered_json d;
  d["step"] = step;
  d["time"] = time;
  if (n) {
    d["node"] = {{"id", n->id},
                 {"block", p.model.blocks[n->block].name},
                 {"position", {n->position.x, n->position.y, n->position.z}},
                 {"quantity", n->quantity}};
  } else {
    d["node"] = nullptr;
  }
  if (last_finite_frame >= 0)
    d["last_finite_frame"] = {{"step", last_finite_frame},
                              {"file", fmt::format("fields/step_{:08}.{}", last_finite_frame,
                                                   par::distributed() ? "pvtu" : "vtu")}};
  else
    d["last_finite_frame"] = nullptr;
  d["likely_causes"] = likely_causes(p, cfg);
  return d;
}

}  // namespace peridot
