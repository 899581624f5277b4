#pragma once
// Helpers shared by the tests: read and edit an example's deck, build a problem from deck text,
// find a node, the reverse bond.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/model/energy.hpp"
#include "peridot/problem/problem.hpp"
#include "peridot/solver/explicit.hpp"

namespace peridot::test {

// The text of a deck in examples/ (path relative to it).
inline std::string example_deck(const std::string& path) {
  std::ifstream in(std::string(PERIDOT_SOURCE_DIR) + "/examples/" + path);
  EXPECT_TRUE(in.good()) << "cannot read examples/" << path;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Replaces every occurrence of what (which must occur).
inline std::string edit(std::string text, const std::string& what, const std::string& with) {
  std::size_t at = text.find(what);
  EXPECT_NE(at, std::string::npos) << "'" << what << "' is not in the deck";
  while (at != std::string::npos) {
    text.replace(at, what.size(), with);
    at = text.find(what, at + with.size());
  }
  return text;
}

inline std::unique_ptr<Problem> problem_from_yaml(const std::string& yaml) {
  const config::Config cfg = config::parse_deck(yaml, "test.yaml", ".");
  return build_problem(cfg);
}

// The explicit solver of a problem, at the problem's time step.
inline ExplicitSolver explicit_solver(Problem& prob) {
  return ExplicitSolver(
      prob.model, prob.loads,
      [&prob](bool energy, const std::vector<double>* body) { prob.compute_forces(energy, body); },
      prob.time_step);
}

// The free plate of Lps.EnergyConservation (24 x 8 x 5 spacings of 1 mm; 2D: 24 x 8, 1 mm
// thick) of the given material (a YAML flow map), with a smooth initial velocity field of
// stretching, bending and twisting: (5, 3, 2) m/s times `speed`.
inline std::string free_plate_deck(const std::string& material, double speed, int dimension = 3) {
  const std::string v =
      fmt::format("\"{}*sin(pi*x/0.06)\", \"{}*cos(pi*x/0.06)\"{}", 5 * speed, 3 * speed,
                  dimension == 3 ? fmt::format(", \"{}*sin(pi*(y-0.004)/0.06)\"", 2 * speed) : "");
  if (dimension == 2)
    return fmt::format(
        "discretization: {{spacing: 1.0e-3, horizon_factor: 3.015, dimension: 2, thickness: "
        "1.0e-3}}\n"
        "blocks: [{{name: p, material: m, shape: {{rectangle: {{min: [0, 0], max: [0.024, "
        "0.008]}}}}}}]\n"
        "materials: {{m: {}}}\ninitial_conditions: [{{block: p, velocity: [{}]}}]\n"
        "solver: {{final_time: 1.0e-3}}\n",
        material, v);
  return fmt::format(
      "discretization: {{spacing: 1.0e-3, horizon_factor: 3.015}}\n"
      "blocks: [{{name: p, material: m, shape: {{box: {{min: [0, 0, 0], max: [0.024, 0.008, "
      "0.005]}}}}}}]\n"
      "materials: {{m: {}}}\ninitial_conditions: [{{block: p, velocity: [{}]}}]\n"
      "solver: {{final_time: 1.0e-3}}\n",
      material, v);
}

// An explicit run's energy balance: the initial energy, the largest |KE + SE + dissipated - E0 -
// external work| over the energy steps (every `every` steps), the largest strain energy and the
// dissipated energy at the end.
struct EnergyBalance {
  double initial = 0, worst = 0, peak_strain = 0, dissipated = 0;
  std::size_t broken = 0;
};
inline EnergyBalance explicit_energy_balance(const std::string& deck, int steps, int every) {
  auto prob = problem_from_yaml(deck);
  Model& m = prob->model;
  ExplicitSolver solver = explicit_solver(*prob);
  solver.initialize(true);
  EnergyBalance b;
  b.initial = kinetic_energy(m) + strain_energy(m);
  for (int s = 1; s <= steps; ++s) {
    solver.step(s % every == 0);
    if (s % every != 0) continue;
    const double se = strain_energy(m);
    b.peak_strain = std::max(b.peak_strain, se);
    b.worst = std::max(b.worst, std::abs(kinetic_energy(m) + se + dissipated_energy(m) - b.initial -
                                         solver.external_work()));
  }
  b.dissipated = dissipated_energy(m);
  b.broken = count_broken(m);
  return b;
}

// The model after `steps` explicit steps of the deck (energies every 4th) on each thread count,
// for the tests of bitwise thread invariance; OpenMP's thread count is restored.
inline std::vector<Model> explicit_runs_on_threads(const std::string& deck,
                                                   std::initializer_list<int> threads, int steps) {
  const int before = omp_get_max_threads();
  std::vector<Model> runs;
  for (int nt : threads) {
    omp_set_num_threads(nt);
    auto prob = problem_from_yaml(deck);
    ExplicitSolver solver = explicit_solver(*prob);
    solver.initialize(true);
    for (int s = 1; s <= steps; ++s) solver.step(s % 4 == 0);
    runs.push_back(prob->model);
  }
  omp_set_num_threads(before);
  return runs;
}

// Index of the node nearest to p.
inline std::size_t nearest_node(const Model& m, double x, double y, double z) {
  std::size_t best = 0;
  double bd = INFINITY;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const double d = std::hypot(m.x[3 * i] - x, m.x[3 * i + 1] - y, m.x[3 * i + 2] - z);
    if (d < bd) {
      bd = d;
      best = i;
    }
  }
  return best;
}

// A small random state for kernel comparisons: displacements within +-1.5 um, mid-step
// velocities within +-2 m/s (a breaking bond's energy uses s(n) from u - dt v), dt = 0.1 us.
inline void randomize_state(Model& m) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> du(-1.5e-6, 1.5e-6);
  for (double& u : m.u) u = du(rng);
  std::uniform_real_distribution<double> dv(-2.0, 2.0);
  for (double& v : m.v) v = dv(rng);
  m.step_dt = 1.0e-7;
}

// Position in the bond arrays of bond j -> i (families are sorted), or npos.
inline std::size_t reverse_bond(const Model& m, std::size_t i, std::size_t j) {
  const auto* b = m.families.neighbor.data() + m.families.offset[j];
  const auto* e = m.families.neighbor.data() + m.families.offset[j + 1];
  const auto* it = std::lower_bound(b, e, static_cast<std::uint32_t>(i));
  if (it == e || *it != i) return std::string::npos;
  return static_cast<std::size_t>(it - m.families.neighbor.data());
}

// Sum of term(a, b, c, r) over the integer offsets (a, b, c) != 0 of a simple-cubic lattice
// with r = |(a, b, c)| <= radius (all in units of the spacing): lattice sums computed in the
// tests independently of the library's families.
template <class F>
double lattice_sum3(double radius, F&& term) {
  const int n = static_cast<int>(std::ceil(radius));
  double s = 0;
  for (int a = -n; a <= n; ++a)
    for (int b = -n; b <= n; ++b)
      for (int c = -n; c <= n; ++c) {
        const double d2 = a * a + b * b + c * c;
        if (d2 == 0 || d2 > radius * radius) continue;
        s += term(a, b, c, std::sqrt(d2));
      }
  return s;
}

// The same over a square lattice in the plane: term(a, b, r).
template <class F>
double lattice_sum2(double radius, F&& term) {
  const int n = static_cast<int>(std::ceil(radius));
  double s = 0;
  for (int a = -n; a <= n; ++a)
    for (int b = -n; b <= n; ++b) {
      const double d2 = a * a + b * b;
      if (d2 == 0 || d2 > radius * radius) continue;
      s += term(a, b, std::sqrt(d2));
    }
  return s;
}

}  // namespace peridot::test
