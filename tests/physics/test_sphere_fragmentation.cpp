// The expanding sphere of examples/sphere-fragmentation, reduced to its 3 mm grid (9,843
// nodes): at 50 1/s the sphere cracks but holds together, at 100 1/s it breaks into fragments
// whose mean size is the distance an unloading wave runs while the bonds are loaded to s0
// (c s0 / edot, the example's README), and at 1000 1/s it turns to dust; fragments and dust
// hold the sphere's mass. The periodic cell of the same material (cell.yaml, reduced to a
// 40 mm cube) has no free surface: it breaks everywhere, into Grady-Kipp-distributed fragments
// that shrink as the rate rises.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "../regression/binary.hpp"
#include "../support.hpp"
#include "peridot/post/fragments.hpp"

namespace peridot {
namespace {

struct Outcome {
  post::FragmentPost p;
  double total = 0, largest = 0;  // mass; largest fragment's share
};

// The example deck at the given rate (the sphere at 3 mm; the cell at its 2 mm, 40 mm wide and
// for 20 us).
Outcome run_at(const test::ScratchDir& dir, int rate, bool cell = false) {
  std::string deck = test::example_deck(cell ? "sphere-fragmentation/cell.yaml"
                                             : "sphere-fragmentation/sphere.yaml");
  const std::string r = std::to_string(rate);
  deck = test::edit(deck, "\"250*x\", \"250*y\", \"250*z\"",
                    "\"" + r + "*x\", \"" + r + "*y\", \"" + r + "*z\"");
  if (cell) {
    deck = test::edit(deck, "strain_rate: 250", "strain_rate: " + r);
    deck = test::edit(deck, "0.024", "0.02");
    deck = test::edit(deck, "final_time: 4.0e-5", "final_time: 2.0e-5");
  } else {
    deck = test::edit(deck, "spacing: 2.0e-3", "spacing: 3.0e-3");
  }
  const std::string name = (cell ? "cell" : "rate") + r;
  std::ofstream(dir.path() / (name + ".yaml")) << deck;
  const auto res =
      test::run_peridot({"run", name + ".yaml", "-q", "-o", name}, dir.path(), {.seconds = 600});
  EXPECT_EQ(res.status, 0) << res.err;
  post::FragmentPostOptions opt;
  opt.min_nodes = 4;
  Outcome o;
  o.p = post::analyze_fragments(dir.path() / name, opt);
  o.total = o.p.fragment_mass + o.p.dust_mass;
  if (!o.p.distribution.empty()) o.largest = o.p.distribution.back().mass / o.total;
  return o;
}

TEST(SphereFragmentation, WholeThenFragmentsThenDustAsTheRateRises) {
  test::ScratchDir dir("peridot-sphere");
  const double mass = 3900 * 9843 * 27e-9;  // nodes x rho dx^3
  const Outcome slow = run_at(dir, 50), mid = run_at(dir, 100), fast = run_at(dir, 1000);
  for (const Outcome* o : {&slow, &mid, &fast}) EXPECT_NEAR(o->total, mass, 1e-12 * mass);
  // 50 1/s: one piece holds most of the mass (the example: 79%, the rest surface dust).
  EXPECT_GT(slow.largest, 0.5);
  // 100 1/s: fragments; their mean equivalent diameter against c s0 / edot, with c the P-wave
  // speed sqrt(3K(1 - nu)/((1 + nu) rho)) and s0 = sqrt(5 G0 / (9 K delta)) (12.3 mm; the
  // example measures 11.0 mm).
  EXPECT_GE(mid.p.counted, 10u);
  EXPECT_LT(mid.largest, 0.05);
  const double K = 220e9, delta = 3.015 * 3e-3;
  const double c = std::sqrt(3 * K * 0.75 / (1.25 * 3900));
  const double s0 = std::sqrt(5 * 53.5 / (9 * K * delta));
  EXPECT_NEAR(mid.p.mean_diameter, c * s0 / 100, 0.3 * c * s0 / 100);
  // 1000 1/s: c s0 / edot = 1.2 mm, below the grid: dust.
  EXPECT_GT(fast.p.dust_mass / fast.total, 0.99);
}

TEST(SphereFragmentation, PeriodicCellBreaksEverywhereIntoGradyKippFragments) {
  test::ScratchDir dir("peridot-cell");
  const double mass = 3900 * 20 * 20 * 20 * 8e-9;
  const Outcome slow = run_at(dir, 50, true), fast = run_at(dir, 100, true);
  for (const Outcome* o : {&slow, &fast}) EXPECT_NEAR(o->total, mass, 1e-12 * mass);
  // 50 1/s: where the sphere keeps 79% of its mass in one piece, the cell, with no surface to
  // unload it, breaks throughout (the example at this grid: 11 fragments, 86% dust, none over
  // 6% of the mass), and the fragments' masses follow the Grady-Kipp exponential rather than
  // Mott's form.
  EXPECT_GE(slow.p.counted, 6u);
  EXPECT_LT(slow.largest, 0.1);
  const double dust_slow = slow.p.dust_mass / slow.total;
  EXPECT_GT(dust_slow, 0.5);
  EXPECT_LT(dust_slow, 0.95);
  EXPECT_LT(slow.p.grady_kipp.ks, slow.p.mott.ks);
  // 100 1/s: smaller fragments, more dust.
  EXPECT_LT(fast.p.mean_diameter, 0.75 * slow.p.mean_diameter);
  EXPECT_GT(fast.p.dust_mass / fast.total, dust_slow);
}

}  // namespace
}  // namespace peridot
