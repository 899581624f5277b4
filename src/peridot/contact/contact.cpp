// The contact's set-up, its force evaluation (node-node contact, node_contact.cpp, then the
// rigid surfaces, surfaces.cpp) and what a checkpoint keeps of it.
#include "peridot/contact/contact.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "peridot/core/timer.hpp"

namespace peridot::contact {

Contact::Contact(const Model& m, std::optional<Settings> node_contact,
                 std::vector<Surface> surfaces)
    : settings_(std::move(node_contact)), surfaces_(std::move(surfaces)) {
  nb_ = m.blocks.size();
  if (settings_) {
    const Settings& s = *settings_;
    if (!(s.search_radius > s.radius) || !(s.radius > 0) || !(s.spring_constant > 0))
      throw std::invalid_argument("contact: need 0 < radius < search_radius and k > 0");
    if (!s.friction.empty() && s.friction.size() != s.pairs.size())
      throw std::invalid_argument("contact: one friction coefficient per block pair");
    active_.assign(nb_ * nb_, 0);
    coef_.assign(nb_ * nb_, 0.0);
    mu_.assign(nb_ * nb_, 0.0);
    in_contact_.assign(nb_, 0);
    for (std::size_t q = 0; q < s.pairs.size(); ++q) {
      const auto& p = s.pairs[q];
      active_[p[0] * nb_ + p[1]] = active_[p[1] * nb_ + p[0]] = 1;
      in_contact_[p[0]] = in_contact_[p[1]] = 1;
      const double mu = s.friction.empty() ? 0.0 : s.friction[q];
      if (!(mu >= 0) || !std::isfinite(mu))
        throw std::invalid_argument("contact: a friction coefficient must be finite and >= 0");
      mu_[p[0] * nb_ + p[1]] = mu_[p[1] * nb_ + p[0]] = mu;
      node_friction_ |= mu > 0;
    }
    for (std::size_t a = 0; a < nb_; ++a)
      for (std::size_t b = 0; b < nb_; ++b) {
        const double da = s.horizon ? *s.horizon : m.blocks[a].horizon;
        const double db = s.horizon ? *s.horizon : m.blocks[b].horizon;
        const double k_pi = s.spring_constant / std::numbers::pi;
        // Peridigm visits a pair from both ends, each with its own block's horizon, and applies
        // the force to both nodes each time: A = 9k/pi (da^-5 + db^-5). LAMMPS: 15 c / delta
        // once per pair, c = 18k/(pi delta^4) with the pair's (larger) horizon.
        coef_[a * nb_ + b] = s.form == Settings::Form::Peridigm
                                 ? 9.0 * k_pi * (std::pow(da, -5) + std::pow(db, -5))
                                 : 15.0 * 18.0 * k_pi / std::pow(std::max(da, db), 5);
      }
    off_.assign(m.num_nodes + 1, 0);
  }
  for (const Surface& sf : surfaces_) {
    if (!(sf.friction >= 0) || !std::isfinite(sf.friction))
      throw std::invalid_argument("surface " + sf.name +
                                  ": a friction coefficient must be finite and >= 0");
    surface_friction_ |= sf.friction > 0;
  }
  prev_at_.resize(surfaces_.size());
  prev_force_.resize(surfaces_.size());
}

void Contact::add_forces(Model& m, bool energy) {
  double e = 0, rubbed = 0;
  if (settings_) {
    Stopwatch sw;
    if (must_search(m))
      search(m);
    else
      refresh_view(m);
    stats_.search_seconds += sw.seconds();
    Stopwatch fw;
    e += node_forces(m, energy, &rubbed);
    stats_.force_seconds += fw.seconds();
  }
  if (!surfaces_.empty()) e += surface_forces(m, energy, &rubbed);
  if (energy) energy_ = e;
  // A step's friction work counts once (an evaluation again at the same time counts none).
  if (m.time != friction_counted_at_ && friction() && m.step_dt > 0) {
    friction_work_ += rubbed;
    friction_counted_at_ = m.time;
  }
  ++evaluations_;
}

std::vector<double> Contact::saved() const {
  std::vector<double> s = {energy_, work_, have_prev_ ? 1.0 : 0.0};
  for (std::size_t w = 0; w < surfaces_.size(); ++w)
    for (const Vec3& q : {surfaces_[w].at, surfaces_[w].force, prev_at_[w], prev_force_[w]})
      for (int c = 0; c < 3; ++c) s.push_back(q[c]);
  s.push_back(friction_work_);
  return s;
}

void Contact::restore(const std::vector<double>& s) {
  const std::size_t base = 3 + 12 * surfaces_.size();
  if (s.size() != base && s.size() != base + 1)
    throw std::runtime_error("the checkpoint's contact surfaces differ from the deck's");
  friction_work_ = s.size() > base ? s[base] : 0.0;
  energy_ = s[0];
  work_ = s[1];
  have_prev_ = s[2] != 0;
  std::size_t at = 3;
  for (std::size_t w = 0; w < surfaces_.size(); ++w)
    for (Vec3* q : {&surfaces_[w].at, &surfaces_[w].force, &prev_at_[w], &prev_force_[w]})
      for (int c = 0; c < 3; ++c) (*q)[c] = s[at++];
  last_search_ = -1;  // the list was the one of the state before the restore
}

}  // namespace peridot::contact
