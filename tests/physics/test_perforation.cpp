// The concrete perforation of examples/concrete-perforation on a coarse grid and a 300 mm
// slab (slab at 15 mm, projectile at 5 mm: 5,333 nodes, 341 steps): the rigid ogive projectile
// goes through the free slab at 500 m/s and comes out slower, and the momentum it loses is the
// slab's, to round-off (contact forces are equal and opposite, and a rigid body sums its nodes'
// forces).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "../regression/binary.hpp"
#include "../support.hpp"
#include "peridot/post/csv.hpp"

namespace peridot {
namespace {

TEST(Perforation, TheProjectileSlowsAndMomentumIsConserved) {
  test::ScratchDir dir("peridot-perforation");
  std::string deck = test::example_deck("concrete-perforation/perforation.yaml");
  deck = test::edit(deck, "spacing: 7.5e-3, horizon_factor", "spacing: 1.5e-2, horizon_factor");
  deck = test::edit(deck, "    spacing: 2.5e-3", "    spacing: 5.0e-3");
  deck = test::edit(deck, "radius: 4.0e-3", "radius: 8.0e-3");
  deck = test::edit(deck, "search_radius: 6.0e-3", "search_radius: 1.2e-2");
  // The tip 50 mm up (above the coarse horizon), and a 300 mm slab.
  deck = test::edit(deck, "base: [0, 0, 0.34778]", "base: [0, 0, 0.37278]");
  deck = test::edit(deck, "min: [-0.305, -0.305, 0], max: [0.305, 0.305, 0.178]",
                    "min: [-0.15, -0.15, 0], max: [0.15, 0.15, 0.178]");
  std::ofstream(dir.path() / "coarse.yaml") << deck;
  const auto r =
      test::run_peridot({"run", "coarse.yaml", "-q", "-o", "out"}, dir.path(), {.seconds = 600});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto h = post::read_numeric_csv(dir.path() / "out" / "history.csv", "history.csv");
  const std::size_t vp = h.column("projectile_com_velocity_z"),
                    vs = h.column("slab_com_velocity_z"),
                    zp = h.column("projectile_com_position_z");
  // Masses from the node counts of `peridot check` (5 mm and 15 mm cells).
  const double mp = 533 * 7850 * 1.25e-7, ms = 4800 * 2400 * 3.375e-6;
  const auto& first = h.rows.front();
  const auto& last = h.rows.back();
  EXPECT_DOUBLE_EQ(first[vp], -500.0);
  // Through the slab: the tail has passed its back face (travel > 50 mm gap + 178 mm slab +
  // 144.8 mm projectile).
  EXPECT_LT(last[zp], first[zp] - 0.373);
  const double residual = -last[vp];
  EXPECT_GT(residual, 0.5 * 500);
  EXPECT_LT(residual, 0.95 * 500);
  const double p0 = mp * first[vp] + ms * first[vs], p1 = mp * last[vp] + ms * last[vs];
  EXPECT_NEAR(p1, p0, 1e-9 * std::abs(p0));
  EXPECT_LT(last[vs], 0.0);  // the slab is pushed along
}

}  // namespace
}  // namespace peridot
