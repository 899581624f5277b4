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

using namespace peridot;

namespace {

std::string example_deck(const std::string& path) {
  std::ifstream in(std::string(PERIDOT_SOURCE_DIR) + "/examples/" + path);
  EXPECT_TRUE(in.good()) << "cannot read examples/" << path;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Replaces every occurrence of what (which must occur).
std::string edit(std::string text, const std::string& what, const std::string& with) {
  std::size_t at = text.find(what);
  EXPECT_NE(at, std::string::npos) << "'" << what << "' is not in the deck";
  while (at != std::string::npos) {
    text.replace(at, what.size(), with);
    at = text.find(what, at + with.size());
  }
  return text;
}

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
