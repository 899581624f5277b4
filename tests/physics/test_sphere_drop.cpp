// The concrete sphere drop of examples/concrete-sphere-drop (micro-plastic PMB bonds with
// self-contact, Weibull strengths and jittered nodes), coarse (7.5 mm, 1 ms): the plate arrests the
// sphere, its impulse equals the sphere's change of momentum, crushing (plastic work and broken
// bonds) takes most of the impact energy, and fragments plus dust hold the body's mass. The sphere
// splits along meridian planes: at least three pieces of 2% of the mass or more centred over
// 40 mm from the axis, each thrown outward (four, of 4.8-8.4%, at 11-12 m/s; a cap of 20% sits
// nearer the axis). At this spacing (a horizon of 23 mm in a 150 mm sphere) over half of the
// mass ends as dust (54%); the example's README gives the 5 and 3.75 mm runs (dust 39% and
// 33%).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../regression/binary.hpp"
#include "../support.hpp"
#include "peridot/post/csv.hpp"

namespace peridot {
namespace {

TEST(SphereDrop, ConcreteSphereSplitsWithMomentumAndMassKept) {
  test::ScratchDir dir("peridot-sphere-drop");
  std::string deck = test::example_deck("concrete-sphere-drop/sphere-drop.yaml");
  deck = test::edit(deck, "spacing: 5.0e-3", "spacing: 7.5e-3");
  deck = test::edit(deck, "radius: 6.75e-3", "radius: 1.0125e-2");  // R_c = 1.35 dx
  deck = test::edit(deck, "history: {every: 10}", "history: {every: 1}");
  std::ofstream(dir.path() / "coarse.yaml") << deck;
  const auto r =
      test::run_peridot({"run", "coarse.yaml", "-q", "-o", "out"}, dir.path(), {.seconds = 600});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto h = post::read_numeric_csv(dir.path() / "out" / "history.csv", "history.csv");
  const std::size_t t = h.column("time"), v = h.column("sphere_com_velocity_z"),
                    f = h.column("plate_force_z"), ke = h.column("kinetic_energy"),
                    dis = h.column("dissipated_energy"), n = h.column("fragments"),
                    mean = h.column("mean_fragment_mass"), dust = h.column("dust_mass"),
                    big = h.column("largest_fragment_mass");
  const auto& first = h.rows.front();
  const auto& last = h.rows.back();
  const double M = first[big];  // one fragment at t = 0: the sphere
  EXPECT_NEAR(M, 2400 * 4.0 / 3.0 * M_PI * std::pow(0.075, 3), 0.1 * M);
  EXPECT_DOUBLE_EQ(first[v], -32.4);
  const double e = last[v] / 32.4;
  std::printf("coefficient of restitution %.3f, dust %.1f%%, %g fragments, dissipated %.0f%%\n", e,
              100 * last[dust] / M, last[n], 100 * last[dis] / first[ke]);
  EXPECT_LT(std::abs(e), 0.5);  // arrested
  // The plate's impulse (trapezoidal over the history, every step) is the change of momentum:
  // M dv/dt = -F_plate (the force the sphere exerts on the plate).
  double impulse = 0;
  for (std::size_t k = 1; k < h.rows.size(); ++k)
    impulse -= 0.5 * (h.rows[k][f] + h.rows[k - 1][f]) * (h.rows[k][t] - h.rows[k - 1][t]);
  EXPECT_NEAR(impulse, M * (last[v] - first[v]), 0.02 * M * 32.4);
  // Crushing takes most of the energy.
  EXPECT_GT(last[dis], 0.5 * first[ke]);
  EXPECT_GT(last[dust], 0.0);
  EXPECT_LT(last[dust], 0.8 * M);
  // Fragments and dust hold the body's mass.
  EXPECT_NEAR(last[n] * last[mean] + last[dust], M, 1e-9 * M);
  // The meridian pieces: at least four of 2% of M or more, each moving away from the axis.
  std::filesystem::path table;  // the last step's fragments
  for (const auto& e : std::filesystem::directory_iterator(dir.path() / "out" / "fragments"))
    if (table.empty() || e.path().filename() > table.filename()) table = e.path();
  ASSERT_FALSE(table.empty());
  const auto fr = post::read_numeric_csv(table, table.filename().string());
  const std::size_t mass = fr.column("mass"), x = fr.column("x"), y = fr.column("y"),
                    vx = fr.column("vx"), vy = fr.column("vy");
  int pieces = 0;
  for (const auto& row : fr.rows) {
    if (row[mass] < 0.02 * M) continue;
    const double r = std::hypot(row[x], row[y]);
    if (r < 0.04) continue;  // a cap about the axis (the meridian pieces' centres: 50-65 mm)
    const double outward = (row[x] * row[vx] + row[y] * row[vy]) / r;
    std::printf("piece of %.1f%% at r = %.0f mm, moving outward at %.1f m/s\n", 100 * row[mass] / M,
                1e3 * r, outward);
    EXPECT_GT(outward, 5.0);
    ++pieces;
  }
  EXPECT_GE(pieces, 3);  // four here; one spare for builds that round differently
}

}  // namespace
}  // namespace peridot
