// Periodic cells (neighbor/periodic.hpp, discretization.periodic): every node of a periodic
// lattice has the bulk family, the bonds across a face are twins of each other, a uniformly
// expanding cell stays uniform (no surface anywhere: every node moves ballistically and holds
// the bulk strain energy), momentum is conserved across the faces, and fragments and
// pre-cracks wrap across them.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../support.hpp"
#include "peridot/damage/fragments.hpp"
#include "peridot/run/quasi_static_run.hpp"

using namespace peridot;

namespace {

constexpr double kDx = 1.0e-3;

// A box of nx x ny x nz cells of 1 mm (2D: nx x ny, 1 mm thick) of the given material, periodic
// along `axes` (a YAML list, or "" for none), with extra deck text.
std::string cell_deck(int nx, int ny, int nz, const std::string& axes, const std::string& material,
                      const std::string& extra, double strain_rate = 0, int dimension = 3) {
  const std::string periodic =
      axes.empty() ? ""
                   : fmt::format(", periodic: {{axes: {}, strain_rate: {}}}", axes, strain_rate);
  const std::string shape =
      dimension == 3
          ? fmt::format("{{box: {{min: [0, 0, 0], max: [{}, {}, {}]}}}}", nx * kDx, ny * kDx,
                        nz * kDx)
          : fmt::format("{{rectangle: {{min: [0, 0], max: [{}, {}]}}}}", nx * kDx, ny * kDx);
  return fmt::format(
      "discretization: {{spacing: {}{}{}}}\n"
      "blocks: [{{name: cell, material: m, shape: {}}}]\n"
      "materials: {{m: {}}}\n"
      "{}",
      kDx, dimension == 2 ? ", dimension: 2, thickness: 1.0e-3" : "", periodic, shape, material,
      extra);
}

const std::string kPmb = "{model: pmb, density: 2200, bulk_modulus: 1.5e10}";
const std::string kAtRest = "solver: {time_step: 1.0e-7, steps: 1}\n";
const std::string kLps = "{model: lps, density: 2200, bulk_modulus: 1.5e10, shear_modulus: 1.0e10}";

std::size_t family_size(const Model& m, std::size_t i) {
  return m.families.offset[i + 1] - m.families.offset[i];
}

// The serial index of the node local index j stands for (an image's source, or itself).
std::size_t source_of(const Model& m, std::size_t j) {
  return m.global_index.empty() ? j : m.global_index[j];
}

}  // namespace

TEST(Periodic, EveryNodeHasTheBulkFamilyAndEachBondItsTwin) {
  // A 3D cell periodic in x, y and z, and a 2D one in x and y; delta = 3.015 dx.
  for (int dimension : {3, 2}) {
    SCOPED_TRACE(dimension);
    auto prob = test::problem_from_yaml(
        cell_deck(9, 7, 8, dimension == 3 ? "[x, y, z]" : "[x, y]", kPmb, kAtRest, 0, dimension));
    const Model& m = prob->model;
    const double radius = 3.015;
    const auto bulk = static_cast<std::size_t>(
        dimension == 3 ? test::lattice_sum3(radius, [](int, int, int, double) { return 1.0; })
                       : test::lattice_sum2(radius, [](int, int, double) { return 1.0; }));
    ASSERT_GT(m.num_ghosts, 0u);
    for (std::size_t i = 0; i < m.num_nodes; ++i) ASSERT_EQ(family_size(m, i), bulk) << i;
    // Bond i -> j across a face has its twin j' -> i' with the opposite xi, j' the node j is an
    // image of and i' an image of i.
    for (std::size_t i = 0; i < m.num_nodes; ++i)
      for (std::uint64_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
        const std::size_t j = m.families.neighbor[k], js = source_of(m, j);
        double xi[3];
        for (int d = 0; d < 3; ++d) xi[d] = m.x[3 * j + d] - m.x[3 * i + d];
        bool found = false;
        for (std::uint64_t q = m.families.offset[js]; q < m.families.offset[js + 1] && !found;
             ++q) {
          const std::size_t p = m.families.neighbor[q];
          if (source_of(m, p) != i) continue;
          found = true;
          for (int d = 0; d < 3; ++d)
            EXPECT_NEAR(m.x[3 * p + d] - m.x[3 * js + d], -xi[d], 1e-15) << i << " " << j;
        }
        ASSERT_TRUE(found) << "bond " << i << " -> " << j << " has no twin";
      }
  }
  // Periodic in x only: a node on an x face has the family of the node in the middle of the
  // same row, and the y and z faces stay free surfaces.
  auto prob = test::problem_from_yaml(cell_deck(9, 7, 8, "[x]", kPmb, kAtRest));
  const Model& m = prob->model;
  const std::size_t face = test::nearest_node(m, 0.5e-3, 3.5e-3, 0.5e-3);
  const std::size_t middle = test::nearest_node(m, 4.5e-3, 3.5e-3, 0.5e-3);
  const std::size_t inside = test::nearest_node(m, 4.5e-3, 3.5e-3, 4.5e-3);
  EXPECT_EQ(family_size(m, face), family_size(m, middle));
  EXPECT_LT(family_size(m, middle), family_size(m, inside));
}

TEST(Periodic, ExpandingCellStaysUniformWithTheBulkStrainEnergy) {
  // v = edot (x - c) and a cell stretching at edot: every bond stretches by e = edot t, every
  // node moves ballistically. LPS holds W = K theta^2 / 2 with theta = 3 e exactly at every
  // node (its deviatoric extension is zero); PMB holds W = (c e^2 / 4) sum_j |xi| V_j, the
  // same at every node. Without periodicity the surface nodes hold less.
  const double edot = 200, K = 1.5e10;
  const int nx = 8, ny = 7, nz = 9;
  const std::string velocity = fmt::format(
      "initial_conditions: [{{block: cell, velocity: [\"{0}*(x-{1})\", \"{0}*(y-{2})\", "
      "\"{0}*(z-{3})\"]}}]\nsolver: {{time_step: 1.0e-7, steps: 25}}\n",
      edot, nx * kDx / 2, ny * kDx / 2, nz * kDx / 2);
  for (const std::string& material : {kLps, kPmb}) {
    SCOPED_TRACE(material);
    for (const bool periodic : {true, false}) {
      auto prob = test::problem_from_yaml(
          cell_deck(nx, ny, nz, periodic ? "[x, y, z]" : "", material, velocity, edot));
      Model& m = prob->model;
      ExplicitSolver solver = test::explicit_solver(*prob);
      solver.initialize(false);
      for (int s = 0; s < 25; ++s) solver.step(s == 24);
      const double t = solver.time(), e = edot * t;
      double wmin = 1e300, wmax = 0, umax = 0, uerr = 0;
      for (std::size_t i = 0; i < m.num_nodes; ++i) {
        wmin = std::min(wmin, m.strain_energy_density[i]);
        wmax = std::max(wmax, m.strain_energy_density[i]);
        const double c[3] = {nx * kDx / 2, ny * kDx / 2, nz * kDx / 2};
        for (int d = 0; d < 3; ++d) {
          const double exact = e * (m.x[3 * i + d] - c[d]);
          umax = std::max(umax, std::abs(exact));
          uerr = std::max(uerr, std::abs(m.u[3 * i + d] - exact));
        }
      }
      if (!periodic) {
        EXPECT_LT(wmin, 0.7 * wmax);  // surface nodes: what periodicity removes
        continue;
      }
      EXPECT_LT(uerr, 1e-10 * umax);
      EXPECT_LT(wmax - wmin, 1e-10 * wmax);
      if (material == kLps) {
        EXPECT_NEAR(wmax, 0.5 * K * 9 * e * e, 1e-9 * wmax);
      } else {
        const double c = prob->pairs.c_of(0, 0);
        const double sum = test::lattice_sum3(3.015, [](int, int, int, double r) { return r; }) *
                           kDx * kDx * kDx * kDx;  // sum_j |xi| V_j
        EXPECT_NEAR(wmax, 0.25 * c * e * e * sum, 1e-9 * wmax);
      }
    }
  }
}

TEST(Periodic, MomentumIsConservedAcrossTheFaces) {
  // A velocity field periodic in the box, with no net momentum at the start: bonds across the
  // faces push both ends equally, so the momentum stays zero to round-off.
  const std::string deck =
      cell_deck(10, 8, 7, "[x, y, z]", kLps,
                "initial_conditions: [{block: cell, velocity: [\"3*sin(2*pi*y/0.008)\", "
                "\"2*cos(2*pi*z/0.007)\", \"sin(2*pi*x/0.01)*cos(2*pi*y/0.008)\"]}]\n"
                "solver: {time_step: 5.0e-8, steps: 60}\n");
  auto prob = test::problem_from_yaml(deck);
  Model& m = prob->model;
  ExplicitSolver solver = test::explicit_solver(*prob);
  solver.initialize(false);
  double scale = 0;
  for (std::size_t i = 0; i < m.num_nodes; ++i)
    for (int d = 0; d < 3; ++d) scale += m.density[i] * m.volume[i] * std::abs(m.v[3 * i + d]);
  for (int s = 0; s < 60; ++s) solver.step(false);
  double moved = 0;
  for (int d = 0; d < 3; ++d) {
    double p = 0;
    for (std::size_t i = 0; i < m.num_nodes; ++i) p += m.density[i] * m.volume[i] * m.v[3 * i + d];
    EXPECT_LT(std::abs(p), 1e-12 * scale) << d;
  }
  // The nodes did move: the field is not at rest.
  for (std::size_t i = 0; i < m.num_nodes; ++i) moved = std::max(moved, std::abs(m.u[3 * i]));
  EXPECT_GT(moved, 1e-7);
}

TEST(Periodic, FragmentsAndPrecracksWrapAcrossTheFaces) {
  // A bar periodic in x is a ring: one cut leaves it whole, two cut it in two. Without
  // periodicity one cut makes two pieces, two make three. A cut on the face itself (x = 0)
  // cuts the bonds that cross the face from both sides.
  auto fragments = [](const std::string& axes, const std::vector<double>& cuts) {
    std::string pre = "precracks:\n";
    for (double x : cuts)
      pre += fmt::format(
          "  - {{rectangle: {{corner: [{}, -0.001, -0.001], edge1: [0, 0.01, 0], edge2: [0, 0, "
          "0.01]}}}}\n",
          x);
    auto prob = test::problem_from_yaml(cell_deck(20, 7, 7, axes, kPmb, pre + kAtRest));
    const Model& m = prob->model;
    std::vector<double> damage, label;
    compute_damage(m, damage);
    label_fragments(m, damage, 1.0, label);
    const FragmentSummary s = fragment_statistics(m, label);
    EXPECT_NEAR(
        s.dust_mass +
            [&] {
              double f = 0;
              for (const auto& fr : s.fragments) f += fr.mass;
              return f;
            }(),
        s.total_mass, 1e-12 * s.total_mass);
    // Every cut bond's twin is cut.
    for (std::size_t i = 0; i < m.num_nodes; ++i)
      for (std::uint64_t k = m.families.offset[i]; k < m.families.offset[i + 1]; ++k) {
        const std::size_t j = m.families.neighbor[k], js = source_of(m, j);
        for (std::uint64_t q = m.families.offset[js]; q < m.families.offset[js + 1]; ++q)
          if (source_of(m, m.families.neighbor[q]) == i) {
            EXPECT_EQ(m.intact[q], m.intact[k]) << i << " " << j;
          }
      }
    return s.fragments.size();
  };
  EXPECT_EQ(fragments("[x]", {}), 1u);
  EXPECT_EQ(fragments("[x]", {0.0101}), 1u);
  EXPECT_EQ(fragments("[x]", {0.0051, 0.0151}), 2u);
  EXPECT_EQ(fragments("[x]", {0.0}), 1u);
  EXPECT_EQ(fragments("[x]", {0.0, 0.0101}), 2u);
  EXPECT_EQ(fragments("", {0.0101}), 2u);
  EXPECT_EQ(fragments("", {0.0051, 0.0151}), 3u);
}

TEST(Periodic, NewtonAndRelaxationAgreeOnAPlatePeriodicInItsPlane) {
  // A plate periodic in x and y, its bottom layer held and its top layer pushed down by 2 um:
  // a plate infinite in its plane, in uniaxial strain. Every node of a layer moves alike, and
  // Newton (its tangent's columns for images are their sources') reaches relaxation's
  // equilibrium.
  auto solve = [](const std::string& material, const std::string& method) {
    const std::string deck =
        cell_deck(8, 7, 6, "[x, y]", material,
                  "node_sets:\n"
                  "  bottom: {box: {min: [0, 0, 0], max: [0.008, 0.007, 0.001]}}\n"
                  "  top: {box: {min: [0, 0, 0.005], max: [0.008, 0.007, 0.006]}}\n"
                  "boundary_conditions:\n"
                  "  - {node_set: bottom, displacement: [0, 0, 0]}\n"
                  "  - {node_set: top, displacement: [0, 0, \"-2.0e-6 * t\"]}\n"
                  "solver: {type: quasi_static, final_time: 1.0, steps: 2, method: " +
                      method + ", tolerance: 1.0e-10}\n");
    auto prob = test::problem_from_yaml(deck);
    const config::Config cfg = config::parse_deck(deck, "test.yaml", ".");
    QuasiStaticSolver qs = quasi_static_solver(*prob, quasi_static_options(cfg.solver, 2));
    qs.initialize(false);
    for (int s = 0; s < 2; ++s) {
      const LoadStepReport rep = qs.step(false);
      EXPECT_TRUE(rep.converged) << method << " step " << s + 1 << ": " << rep.message;
      // The problem is linear: with the exact tangent Newton needs no fallback and a few
      // iterations (a tangent that missed the bonds across the faces would need many).
      if (method == "newton") {
        EXPECT_EQ(rep.fallbacks, 0);
        EXPECT_LE(rep.iterations, 3) << "step " << s + 1;
      }
    }
    return std::vector<double>(prob->model.u.begin(),
                               prob->model.u.begin() + 3 * prob->model.num_nodes);
  };
  for (const std::string& material : {kPmb, kLps}) {
    SCOPED_TRACE(material);
    const std::vector<double> newton = solve(material, "newton");
    const std::vector<double> relax = solve(material, "relaxation");
    auto prob = test::problem_from_yaml(cell_deck(8, 7, 6, "[x, y]", material, kAtRest));
    const Model& m = prob->model;
    double scale = 0, diff = 0, spread = 0;
    for (double v : newton) scale = std::max(scale, std::abs(v));
    ASSERT_GT(scale, 1e-7);
    for (std::size_t k = 0; k < newton.size(); ++k)
      diff = std::max(diff, std::abs(newton[k] - relax[k]));
    // Every node of a layer moves as the layer's first node: in z alike, in x and y not at all.
    for (std::size_t i = 0; i < m.num_nodes; ++i) {
      const std::size_t first = test::nearest_node(m, 0.5e-3, 0.5e-3, m.x[3 * i + 2]);
      spread = std::max(spread, std::abs(newton[3 * i + 2] - newton[3 * first + 2]));
      spread = std::max({spread, std::abs(newton[3 * i]), std::abs(newton[3 * i + 1])});
    }
    EXPECT_LT(diff, 1e-5 * scale);
    EXPECT_LT(spread, 1e-9 * scale);
  }
}
