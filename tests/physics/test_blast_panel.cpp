// The blast panel of examples/blast-panel, reduced to a 20 mm grid (4,500 nodes, 1.5 ms): a
// Friedlander pulse of 3 MPa cracks the clamped concrete panel, which holds together and
// deflects by less than a millimetre; one of 10 MPa breaches it (the centre is driven out and
// most of the panel turns to dust), as the full example shows.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "../regression/binary.hpp"
#include "../support.hpp"
#include "peridot/post/csv.hpp"
#include "peridot/post/fragments.hpp"

namespace peridot {
namespace {

struct Panel {
  post::FragmentPost fragments;
  double largest = 0;  // the heaviest fragment's share of the mass
  double peak_w = 0, final_w = 0;
};

Panel run_at(const test::ScratchDir& dir, const std::string& peak) {
  std::string deck = test::example_deck("blast-panel/blast-panel.yaml");
  deck = test::edit(deck, "spacing: 1.0e-2", "spacing: 2.0e-2");
  deck = test::edit(deck, "friedlander(t, 10.0e6,", "friedlander(t, " + peak + ",");
  deck = test::edit(deck, "final_time: 2.0e-3", "final_time: 1.5e-3");
  const std::string name = "p" + peak;
  std::ofstream(dir.path() / (name + ".yaml")) << deck;
  const auto r =
      test::run_peridot({"run", name + ".yaml", "-q", "-o", name}, dir.path(), {.seconds = 600});
  EXPECT_EQ(r.status, 0) << r.err;
  Panel p;
  post::FragmentPostOptions opt;
  opt.min_nodes = 4;
  p.fragments = post::analyze_fragments(dir.path() / name, opt);
  const double total = p.fragments.fragment_mass + p.fragments.dust_mass;
  EXPECT_NEAR(total, 2400 * 0.6 * 0.6 * 0.1, 1e-9);
  if (!p.fragments.distribution.empty()) p.largest = p.fragments.distribution.back().mass / total;
  const auto h = post::read_numeric_csv(dir.path() / name / "history.csv", "history.csv");
  const std::size_t w = h.column("centre_disp_z");
  for (const auto& row : h.rows) p.peak_w = std::min(p.peak_w, row[w]);
  p.final_w = h.rows.back()[w];
  return p;
}

TEST(BlastPanel, ThreeMegapascalsCrackThePanelTenBreachIt) {
  test::ScratchDir dir("peridot-blast");
  const Panel low = run_at(dir, "3.0e6"), high = run_at(dir, "10.0e6");
  // 3 MPa: one piece keeps most of the mass; the back face moves by under 1 mm (0.58 mm).
  EXPECT_GT(low.largest, 0.6);
  EXPECT_LT(-low.peak_w, 1e-3);
  EXPECT_GT(-low.peak_w, 1e-4);
  // 10 MPa: the centre is driven out (11 mm at 1.5 ms and still moving), no piece holds half.
  EXPECT_LT(high.final_w, -5e-3);
  EXPECT_LT(high.largest, 0.5);
}

}  // namespace
}  // namespace peridot
