// A very coarse ceramic tile struck by a rod (examples/ceramic-tile at a fraction of the
// resolution and a third of the width): the rod slows, the tile is damaged under it, no tile
// node gets through the rod, and the run is identical for 1 and 2 threads. Then the same strike
// with an eroding rod (elastic-plastic with failure, examples/ceramic-tile/
// ceramic-tile-eroding.yaml): the rod loses part of its mass and keeps a residual fragment.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <string>

#include "../support.hpp"
#include "peridot/damage/fragments.hpp"
#include "peridot/rigid/rigid.hpp"

namespace peridot {
namespace {

const char* kCoarseTile = R"(
discretization: {spacing: 1.5e-3, jitter: 0.05}
materials:
  alumina: {model: lps, density: 3900, bulk_modulus: 220.0e9, shear_modulus: 152.0e9,
            failure: {fracture_energy: 53.5}}
  wha: {model: lps, density: 17600, youngs_modulus: 360.0e9, poissons_ratio: 0.29}
blocks:
  - {name: tile, material: alumina, horizon: 4.5e-3,
     shape: {box: {min: [-0.015, -0.015, 0], max: [0.015, 0.015, 0.0127]}}}
  - {name: rod, material: wha, spacing: 1.0e-3, horizon: 3.0e-3,
     shape: {cylinder: {base: [0, 0, 0.0178], axis: [0, 0, 1], radius: 3.0e-3, length: 0.02}}}
initial_conditions:
  - {block: rod, velocity: [0, 0, -903.9]}
contact: {radius: 3.0e-3, spring_constant: 0.9e10, search_radius: 4.5e-3, search_every: 10,
          pairs: [[tile, rod]]}
solver: {final_time: 2.5e-5}
)";

struct Outcome {
  std::vector<double> u;
  double rod_v = 0, damage_under = 0, worst_balance = 0;
  double depth = 0;  // deepest tile node inside the rod, above its nose
};

Outcome strike(int threads) {
  omp_set_num_threads(threads);
  auto prob = test::problem_from_yaml(kCoarseTile);
  Model& m = prob->model;
  auto solver = test::explicit_solver(*prob);
  solver.initialize(true);
  const double e0 = kinetic_energy(m);
  const BlockInfo &tile = m.blocks[0], &rod = m.blocks[1];
  Outcome out;
  for (long s = 1; s <= prob->steps; ++s) {
    const bool energy = s % 10 == 0;
    solver.step(energy);
    if (!energy) continue;
    const double e =
        kinetic_energy(m) + strain_energy(m) + prob->contact->energy() + dissipated_energy(m);
    out.worst_balance = std::max(out.worst_balance, std::abs(e - e0) / e0);
    const Vec3 axis = rigid::block_motion(m, rod).position;
    double zlo = INFINITY;  // the rod's nose
    for (std::size_t j = rod.begin; j < rod.end; ++j)
      zlo = std::min(zlo, m.x[3 * j + 2] + m.u[3 * j + 2]);
    // Tile nodes inside the rod's core (radius 3 mm less a rod spacing): some rod node lies more
    // than a contact radius below it and another more than a contact radius above it, both within
    // half a rod spacing laterally (the tile node sits in a column of rod material).
    for (std::size_t i = tile.begin; i < tile.end; ++i) {
      const double x = m.x[3 * i] + m.u[3 * i], y = m.x[3 * i + 1] + m.u[3 * i + 1],
                   z = m.x[3 * i + 2] + m.u[3 * i + 2];
      if (std::hypot(x - axis.x, y - axis.y) > 2.0e-3) continue;  // the rod's core
      bool below = false, above = false;
      for (std::size_t j = rod.begin; j < rod.end; ++j) {
        const double dx = m.x[3 * j] + m.u[3 * j] - x, dy = m.x[3 * j + 1] + m.u[3 * j + 1] - y,
                     dz = m.x[3 * j + 2] + m.u[3 * j + 2] - z;
        if (std::hypot(dx, dy) > 0.5e-3) continue;
        below |= dz < -1.0e-3;
        above |= dz > 1.0e-3;
      }
      if (below && above) out.depth = std::max(out.depth, z - zlo);
    }
  }
  out.rod_v = rigid::block_motion(m, rod).velocity.z;
  std::vector<double> damage;
  compute_damage(m, damage);
  double sum = 0;
  int count = 0;
  for (std::size_t i = tile.begin; i < tile.end; ++i)
    if (std::hypot(m.x[3 * i], m.x[3 * i + 1]) < 3.0e-3) {
      sum += damage[i];
      ++count;
    }
  out.damage_under = sum / count;
  out.u = m.u;
  return out;
}

TEST(Impact, CoarseTileSlowsTheRodAndIsDamagedUnderIt) {
  const int threads = omp_get_max_threads();
  const Outcome one = strike(1);
  const Outcome two = strike(2);
  omp_set_num_threads(threads);
  EXPECT_LT(one.rod_v, 0.0);            // still going through
  EXPECT_GT(one.rod_v, -0.95 * 903.9);  // but slower
  EXPECT_GT(one.damage_under, 0.5);     // the tile under the rod is broken
  // Nothing gets through the rod. With the study's spring constant and a contact radius of two
  // tile spacings (three rod spacings) a few tile nodes embed in the nose for a while (7.6 mm
  // deep at most, measured); none gets past the middle of the 20 mm rod. With a radius of 2 mm
  // (1.3 tile spacings) they tunnel 15 mm in: the contact radius must span the lattice.
  EXPECT_LT(one.depth, 10.0e-3);
  EXPECT_LT(one.worst_balance, 2e-2);  // energy: kinetic + strain + contact + dissipated
  // Contact, like the bonds, gives the same result for any thread count.
  ASSERT_EQ(one.u.size(), two.u.size());
  for (std::size_t k = 0; k < one.u.size(); ++k) ASSERT_EQ(one.u[k], two.u[k]) << k;
  std::printf("rod %.1f m/s, damage under the rod %.2f, balance %.2g, embedding %.3g mm\n",
              one.rod_v, one.damage_under, one.worst_balance, one.depth * 1e3);
}

// The coarse tile struck by a tungsten heavy alloy rod that yields and breaks (the yield stress
// and hardening of examples/ceramic-tile/ceramic-tile-eroding.yaml; a critical stretch of 0.05:
// this coarse rod's bonds are longer, and at the example's 0.10 it keeps 10.14 of 11.26 g). The
// residual rod is its largest fragment, the fragment labels telling the rod's (a label is the
// smallest serial index of its nodes, and no bond joins the rod to the tile).
TEST(Impact, ElasticPlasticRodErodesAndKeepsAResidualFragment) {
  std::string deck = kCoarseTile;
  const std::string lps =
      "wha: {model: lps, density: 17600, youngs_modulus: 360.0e9, "
      "poissons_ratio: 0.29}";
  const auto at = deck.find(lps);
  ASSERT_NE(at, std::string::npos);
  deck.replace(at, lps.size(),
               "wha: {model: elastic_plastic, density: 17600, youngs_modulus: 360.0e9,\n"
               "        poissons_ratio: 0.29, yield_stress: 1.506e9, hardening_modulus: 5.0e8,\n"
               "        failure: {critical_stretch: 0.05}}");
  auto prob = test::problem_from_yaml(deck);
  Model& m = prob->model;
  auto solver = test::explicit_solver(*prob);
  solver.initialize(true);
  const BlockInfo& rod = m.blocks[1];
  auto momentum_z = [&] {
    double p = 0;
    for (std::size_t i = 0; i < m.num_nodes; ++i) p += m.density[i] * m.volume[i] * m.v[3 * i + 2];
    return p;
  };
  const double e0 = kinetic_energy(m), p0 = momentum_z();
  double rod_mass = 0;
  for (std::size_t i = rod.begin; i < rod.end; ++i) rod_mass += m.density[i] * m.volume[i];
  double worst_balance = 0;
  for (long s = 1; s <= prob->steps; ++s) {
    const bool energy = s % 10 == 0;
    solver.step(energy);
    if (!energy) continue;
    const double e =
        kinetic_energy(m) + strain_energy(m) + prob->contact->energy() + dissipated_energy(m);
    worst_balance = std::max(worst_balance, std::abs(e - e0) / e0);
  }
  std::vector<double> damage, label;
  compute_damage(m, damage);
  label_fragments(m, damage, 0.5, label);
  const FragmentSummary sum = fragment_statistics(m, label);
  const Fragment* residual = nullptr;  // the heaviest first: the first of the rod's
  for (const Fragment& f : sum.fragments)
    if (f.label >= static_cast<std::int64_t>(rod.begin)) {
      residual = &f;
      break;
    }
  ASSERT_NE(residual, nullptr);
  const double* eq = m.state.find("plastic_strain", 1)->read();
  double eq_max = 0;
  for (std::size_t i = rod.begin; i < rod.end; ++i) eq_max = std::max(eq_max, eq[i]);
  const double rod_v = rigid::block_motion(m, rod).velocity.z;
  std::printf(
      "residual rod %.2f g of %.2f g at %.1f m/s, rod %.1f m/s, plastic strain %.2f, "
      "balance %.2g, momentum %.2g\n",
      residual->mass * 1e3, rod_mass * 1e3, residual->velocity.z, rod_v, eq_max, worst_balance,
      std::abs(momentum_z() - p0) / std::abs(p0));
  EXPECT_GT(eq_max, 0.1);  // the nose flows
  // Measured: 5.46 g of 11.26 g come out whole at 732 m/s (the rod's centre of mass 665 m/s), the
  // rest is dust. (At a critical stretch of 0.10 the rod keeps 10.14 g since the dilatation is
  // the elastic one: docs/theory.md, elastic_plastic.)
  EXPECT_LT(residual->mass, 0.9 * rod_mass);   // the rod erodes
  EXPECT_GT(residual->mass, 0.25 * rod_mass);  // but a residual rod comes out
  EXPECT_LT(residual->velocity.z, 0.0);        // still going through
  EXPECT_GT(rod_v, -0.95 * 903.9);             // but slower
  // Contact forces come in equal and opposite pairs and the bonds' too: momentum is kept.
  EXPECT_LT(std::abs(momentum_z() - p0), 1e-9 * std::abs(p0));
  // kinetic + strain + contact + dissipated: 4.6e-4 measured (8e-3 with the elastic LPS rod;
  // 1.6e-2 before elastic_plastic's force was the gradient of its energy in families that have
  // lost bonds, its breaking bonds were charged as LPS's are and its dilatation was the elastic
  // one).
  EXPECT_LT(worst_balance, 2e-3);
}

}  // namespace
}  // namespace peridot
