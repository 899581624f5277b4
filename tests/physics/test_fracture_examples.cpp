// Reduced versions of the fracture validation examples (examples/rock-flaws,
// examples/glass-branching, examples/kalthoff-winkler): each deck is read from the examples
// folder, coarsened, and run in-process; the checks are the physics the full example shows.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "../support.hpp"
#include "peridot/post/cracks.hpp"

using namespace peridot;

namespace {

using test::edit;
using test::example_deck;

// The 2D top view of a field on the lattice: cell (ix, iy) of spacing dx from the lowest node.
struct Grid {
  int nx = 0, ny = 0;
  double x0 = 0, y0 = 0, dx = 0;
  std::vector<double> v;
  double at(int ix, int iy) const { return v[static_cast<std::size_t>(iy) * nx + ix]; }
};

Grid top_view(const Model& m, const std::vector<double>& field, double dx) {
  Grid g;
  g.dx = dx;
  g.x0 = g.y0 = INFINITY;
  double x1 = -INFINITY, y1 = -INFINITY;
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    g.x0 = std::min(g.x0, m.x[3 * i]);
    g.y0 = std::min(g.y0, m.x[3 * i + 1]);
    x1 = std::max(x1, m.x[3 * i]);
    y1 = std::max(y1, m.x[3 * i + 1]);
  }
  g.nx = static_cast<int>(std::lround((x1 - g.x0) / dx)) + 1;
  g.ny = static_cast<int>(std::lround((y1 - g.y0) / dx)) + 1;
  g.v.assign(static_cast<std::size_t>(g.nx) * g.ny, 0.0);
  for (std::size_t i = 0; i < m.num_nodes; ++i) {
    const int ix = static_cast<int>(std::lround((m.x[3 * i] - g.x0) / dx));
    const int iy = static_cast<int>(std::lround((m.x[3 * i + 1] - g.y0) / dx));
    double& c = g.v[static_cast<std::size_t>(iy) * g.nx + ix];
    c = std::max(c, field[i]);
  }
  return g;
}

// Cells reachable from the cells where start is true, through cells with value >= threshold
// (8-connected).
std::vector<std::uint8_t> flood(const Grid& g, double threshold,
                                const std::vector<std::uint8_t>& start) {
  std::vector<std::uint8_t> seen(g.v.size(), 0);
  std::vector<int> stack;
  for (std::size_t c = 0; c < g.v.size(); ++c)
    if (start[c] && g.v[c] >= threshold) {
      seen[c] = 1;
      stack.push_back(static_cast<int>(c));
    }
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    const int ix = c % g.nx, iy = c / g.nx;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int jx = ix + dx, jy = iy + dy;
        if (jx < 0 || jy < 0 || jx >= g.nx || jy >= g.ny) continue;
        const int k = jy * g.nx + jx;
        if (seen[k] || g.v[k] < threshold) continue;
        seen[k] = 1;
        stack.push_back(k);
      }
  }
  return seen;
}

}  // namespace

// Two coplanar flaws in rock under uniaxial tension, at a 1 mm spacing (the example: 0.5 mm).
// The first bonds to break (beyond the flaws' own cuts) are at the flaw tips; by the end a
// damaged band runs from the left edge to the right edge through both flaws (wing cracks normal
// to the load, the rock bridge between the flaws broken: coalescence); the grips are intact.
TEST(FractureExamples, RockFlawsCoalesceUnderTension) {
  std::string deck = example_deck("rock-flaws/rock-flaws-coplanar.yaml");
  deck = edit(deck, "spacing: 0.5e-3", "spacing: 1.0e-3");
  deck = edit(deck, "0.0485]", "0.047]");  // grips: the outer 3 rows at the new spacing
  auto prob = test::problem_from_yaml(deck);
  Model& m = prob->model;
  const double dx = 1e-3, delta = 3.015e-3;
  // The flaw tips, from the deck: two 10 mm flaws at 30 degrees, centres at +-10 mm along 30.
  const double c30 = std::cos(std::numbers::pi / 6), s30 = std::sin(std::numbers::pi / 6);
  std::vector<std::array<double, 2>> tips;
  for (double centre : {-10e-3, 10e-3})
    for (double end : {-5e-3, 5e-3}) tips.push_back({(centre + end) * c30, (centre + end) * s30});

  auto solver = test::explicit_solver(*prob);
  solver.initialize(false);
  const std::vector<std::uint8_t> intact0 = m.intact;  // the flaws' cuts only
  const std::size_t cut = m.precracked_bonds;
  bool first_checked = false;
  for (long s = 1; s <= prob->steps; ++s) {
    solver.step(false);
    if (first_checked || count_broken(m) == cut) continue;
    first_checked = true;
    // Every node with a freshly broken bond lies within 2 horizons of a flaw tip.
    std::size_t nodes = 0;
    for (std::size_t i = 0; i < m.num_nodes; ++i) {
      bool fresh = false;
      for (std::uint64_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k)
        fresh |= intact0[k] && !m.intact[k];
      if (!fresh) continue;
      ++nodes;
      double best = INFINITY;
      for (const auto& t : tips)
        best = std::min(best, std::hypot(m.x[3 * i] - t[0], m.x[3 * i + 1] - t[1]));
      EXPECT_LE(best, 2 * delta) << "a bond broke first at (" << m.x[3 * i] << ", "
                                 << m.x[3 * i + 1] << "), far from the flaw tips";
    }
    EXPECT_GT(nodes, 0u);
    EXPECT_GT(solver.time(), 50e-6) << "failure before the load ramp ended";
  }
  ASSERT_TRUE(first_checked) << "no bond broke";
  std::vector<double> damage;
  compute_damage(m, damage);
  const Grid g = top_view(m, damage, dx);
  std::vector<std::uint8_t> left(g.v.size(), 0);
  for (int iy = 0; iy < g.ny; ++iy) left[static_cast<std::size_t>(iy) * g.nx] = 1;
  const auto reach = flood(g, 0.35, left);
  bool right = false;
  for (int iy = 0; iy < g.ny; ++iy) right |= reach[static_cast<std::size_t>(iy) * g.nx + g.nx - 1];
  EXPECT_TRUE(right) << "no damaged path from the left edge to the right edge";
  // The path passes both flaws (their centres' cells lie next to it) and the grips are whole.
  for (double centre : {-10e-3, 10e-3}) {
    const int ix = static_cast<int>(std::lround((centre * c30 - g.x0) / dx));
    const int iy = static_cast<int>(std::lround((centre * s30 - g.y0) / dx));
    bool near = false;
    for (int dy = -3; dy <= 3; ++dy)
      for (int dxx = -3; dxx <= 3; ++dxx) near |= reach[(iy + dy) * g.nx + ix + dxx] != 0;
    EXPECT_TRUE(near) << "the through-going crack misses the flaw at " << centre;
  }
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    if (std::abs(m.x[3 * i + 1]) > 0.047) {
      ASSERT_EQ(damage[i], 0.0) << "a grip is damaged";
    }
}

namespace {

// Runs a problem to its end, keeping the damage every `every` steps (and at the end).
struct Frames {
  std::vector<std::vector<double>> damage;
  std::vector<double> times;
};
Frames run_with_frames(Problem& prob, long every) {
  Frames fr;
  auto solver = test::explicit_solver(prob);
  solver.initialize(false);
  std::vector<double> d;
  compute_damage(prob.model, d);
  fr.damage.push_back(d);
  fr.times.push_back(0);
  for (long s = 1; s <= prob.steps; ++s) {
    solver.step(false);
    if (s % every == 0 || s == prob.steps) {
      compute_damage(prob.model, d);
      fr.damage.push_back(d);
      fr.times.push_back(solver.time());
    }
  }
  return fr;
}

// Rayleigh wave speed over the shear speed for a shear / longitudinal speed ratio k: the root
// in (0, 1) of (2 - x^2)^2 = 4 sqrt(1 - k^2 x^2) sqrt(1 - x^2).
double rayleigh_ratio(double k) {
  auto f = [k](double x) {
    return (2 - x * x) * (2 - x * x) - 4 * std::sqrt(1 - k * k * x * x) * std::sqrt(1 - x * x);
  };
  double lo = 0.5, hi = 1.0;  // f(lo) < 0 < f(hi) for 0 <= nu < 1/2
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

// The glass plate at a 0.5 mm spacing (delta = 1.5 mm; the example: 0.25 mm, 1 mm): the crack
// runs from the pre-crack tip, stays below the Rayleigh speed of the model (plane stress,
// nu = 1/3), branches, and the two branches are mirror images about the pre-crack line within
// 2 spacings.
TEST(FractureExamples, GlassCrackBranchesBelowTheRayleighSpeed) {
  std::string deck = example_deck("glass-branching/glass-2d.yaml");
  deck = edit(deck, "spacing: 0.25e-3", "spacing: 0.5e-3");
  deck = edit(deck, "horizon_factor: 4.015", "horizon_factor: 3.015");
  auto prob = test::problem_from_yaml(deck);
  const Frames fr = run_with_frames(*prob, 10);
  post::CrackOptions opt;
  opt.seeds = {{0.05, 0, 0}};
  opt.spacing = 0.5e-3;
  opt.horizon = 3.015 * 0.5e-3;
  const post::CrackHistory h = post::analyze_cracks(prob->model.x, fr.damage, fr.times, opt);
  ASSERT_FALSE(h.frames.empty());
  EXPECT_GE(h.events.size(), 1u) << "the crack did not branch";
  const double E = 72e9, rho = 2440, nu = 1.0 / 3.0;
  const double cs = std::sqrt(E / (2 * (1 + nu) * rho)), cl = std::sqrt(E / ((1 - nu * nu) * rho));
  const double cr = cs * rayleigh_ratio(cs / cl);
  EXPECT_NEAR(cr, 3058, 5);  // plane stress nu = 1/3: c_R = 0.9194 c_s
  double fastest = 0;
  for (const auto& f : h.frames)
    for (const auto& t : f.tips) fastest = std::max(fastest, t.speed);
  EXPECT_LT(fastest, cr);
  EXPECT_GT(fastest, 0.3 * cr) << "the crack hardly ran";
  // The last frame's tips: a mirror pair about y = 0.
  const auto& tips = h.frames.back().tips;
  ASSERT_GE(tips.size(), 2u);
  const post::Tip* up = nullptr;
  const post::Tip* down = nullptr;
  for (const auto& t : tips) {
    if (t.position.y > 0 && (!up || t.position.x > up->position.x)) up = &t;
    if (t.position.y < 0 && (!down || t.position.x > down->position.x)) down = &t;
  }
  ASSERT_TRUE(up && down) << "no branch on each side of the pre-crack line";
  EXPECT_LE(std::abs(up->position.x - down->position.x), 2 * 0.5e-3);
  EXPECT_LE(std::abs(up->position.y + down->position.y), 2 * 0.5e-3);
  EXPECT_GT(up->position.y, 5e-3) << "the branches did not spread";
  std::printf(
      "glass (reduced): %zu branching events, fastest tip %.0f m/s = %.2f c_R, tips (%.1f, "
      "%.1f) and (%.1f, %.1f) mm\n",
      h.events.size(), fastest, fastest / cr, up->position.x * 1e3, up->position.y * 1e3,
      down->position.x * 1e3, down->position.y * 1e3);
}

// The Kalthoff-Winkler plate, 2D plane stress at a 1 mm spacing (100 mm deep, 200 mm along the
// struck edge, driven at 16.5 m/s for 120 us): from each notch tip a crack runs to its side
// edge, 75 mm away, at 55-80 degrees to the notch (the least-squares line of its longest
// branch, measured by the crack extraction), symmetric about the centre line; and the run is
// bitwise the same on 1 and 2 threads.
TEST(FractureExamples, KalthoffWinklerCracksRunFromTheNotchTipsToTheSideEdges) {
  const std::string deck = example_deck("kalthoff-winkler/kalthoff-winkler-2d.yaml");
  const int threads = omp_get_max_threads();
  std::vector<double> u1;
  std::vector<std::uint8_t> intact1;
  Frames fr;
  std::unique_ptr<Problem> prob;
  for (int t : {1, 2}) {
    omp_set_num_threads(t);
    prob = test::problem_from_yaml(deck);
    fr = run_with_frames(*prob, 50);
    if (t == 1) {
      u1 = prob->model.u;
      intact1 = prob->model.intact;
    }
  }
  omp_set_num_threads(threads);
  EXPECT_TRUE(prob->model.u == u1) << "displacements differ between 1 and 2 threads";
  EXPECT_TRUE(prob->model.intact == intact1) << "bond states differ between 1 and 2 threads";

  post::CrackOptions opt;
  opt.seeds = {{0.05, 0.025, 0}, {0.05, 0.075, 0}};
  opt.spacing = 1e-3;
  opt.horizon = 3.015e-3;
  const post::CrackHistory h = post::analyze_cracks(prob->model.x, fr.damage, fr.times, opt);
  ASSERT_FALSE(h.frames.empty());
  // Per notch, the longest branch: at this spacing the main crack has short side branches.
  const post::Branch* main[2] = {nullptr, nullptr};
  for (const auto& b : h.frames.back().branches)
    if (b.seed >= 0 && b.seed <= 1 && (!main[b.seed] || b.length > main[b.seed]->length))
      main[b.seed] = &b;
  double angle[2] = {-1, -1};
  for (int s = 0; s < 2; ++s) {
    ASSERT_NE(main[s], nullptr) << "no crack from notch tip " << s;
    ASSERT_FALSE(main[s]->points.empty());
    angle[s] = std::min(main[s]->angle_deg, 180 - main[s]->angle_deg);
    EXPECT_GT(main[s]->length, 0.05) << "notch tip " << s;
    EXPECT_GE(angle[s], 55.0) << "notch tip " << s;
    EXPECT_LE(angle[s], 80.0) << "notch tip " << s;
  }
  // The cracks end at the side edges (y = -50 mm below, y = 150 mm above).
  EXPECT_LT(main[0]->points.back().y, -0.045);
  EXPECT_GT(main[1]->points.back().y, 0.145);
  EXPECT_NEAR(angle[0], angle[1], 3.0);
  std::printf(
      "Kalthoff-Winkler 2D 1 mm: crack angles to the notch %.1f and %.1f degrees, lengths "
      "%.1f and %.1f mm, ends at x = %.1f and %.1f mm\n",
      angle[0], angle[1], main[0]->length * 1e3, main[1]->length * 1e3,
      main[0]->points.back().x * 1e3, main[1]->points.back().x * 1e3);
}
