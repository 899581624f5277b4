// `peridot post impact` on a synthetic run: a tile face with a damaged hole of known radius and
// a known number of radial cracks, and a history with the projectile's velocities.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "peridot/core/error.hpp"
#include "peridot/output/vtu.hpp"
#include "peridot/post/impact.hpp"

namespace peridot {
namespace {

namespace fs = std::filesystem;

// A two-layer tile of spacing 1 mm, 100 x 100 mm, the axis at the origin. Front (z = 1 mm):
// hole of radius 10 mm and 7 radial cracks; back (z = 0): hole of 15 mm and 11 cracks.
fs::path write_run() {
  const fs::path dir =
      fs::temp_directory_path() / ("peridot-post-impact-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "fields");
  std::vector<double> pts, damage, volume;
  std::vector<std::int32_t> block;
  for (int layer = 0; layer < 2; ++layer) {
    const double hole = layer == 1 ? 0.010 : 0.015;
    const int cracks = layer == 1 ? 7 : 11;
    for (int i = -50; i < 50; ++i)
      for (int j = -50; j < 50; ++j) {
        const double x = (i + 0.5) * 1e-3, y = (j + 0.5) * 1e-3, r = std::hypot(x, y);
        double phi = std::atan2(y, x);
        if (phi < 0) phi += 2 * std::numbers::pi;
        // Distance to the nearest crack line (rays at angles 2 pi k / cracks + 0.1).
        double d = INFINITY;
        for (int k = 0; k < cracks; ++k) {
          const double a = 2 * std::numbers::pi * k / cracks + 0.1;
          const double along = x * std::cos(a) + y * std::sin(a);
          if (along > 0) d = std::min(d, std::abs(-x * std::sin(a) + y * std::cos(a)));
        }
        pts.insert(pts.end(), {x, y, layer * 1e-3});
        damage.push_back(r < hole ? 0.9 : (d < 0.7e-3 ? 0.6 : 0.05));
        volume.push_back(1e-9);
        block.push_back(0);
      }
  }
  output::write_vtu(
      dir / "fields/step_00000000.vtu", damage.size(), pts.data(),
      {{"damage", 1, damage.data()}, {"volume", 1, volume.data()}, {"block", 1, block.data()}});
  output::PvdWriter pvd(dir / "fields.pvd");
  pvd.add(1e-5, "fields/step_00000000.vtu");
  // run.json's record of the model: block 0 is the tile.
  std::ofstream(dir / "run.json")
      << R"({"status": "complete", "dimension": 3, "blocks": [{"name": "tile", "material": "a",
      "model": "pmb", "spacing": 0.001, "horizon": 0.003, "nodes": [0, 20000]}],
      "precracks": [], "node_sets": []})";
  std::ofstream(dir / "history.csv")
      << "step,time,rod_com_position_x,rod_com_position_y,rod_com_position_z,rod_com_velocity_x,"
         "rod_com_velocity_y,rod_com_velocity_z\n"
      << "0,0,0,0,0.02,0,0,-903.9\n"
      << "10,1e-5,0,0,0.01,1,2,-682\n";
  return dir;
}

TEST(PostImpact, CountsCracksAndMeasuresHoles) {
  const fs::path dir = write_run();
  post::ImpactOptions opt;
  const auto m = post::measure_impact(dir, opt);
  EXPECT_DOUBLE_EQ(m.initial_velocity, 903.9);
  EXPECT_DOUBLE_EQ(m.exit_velocity, 682);
  EXPECT_NEAR(m.spacing, 1e-3, 1e-12);
  EXPECT_EQ(m.front.nodes, 10000u);
  EXPECT_EQ(m.front.radial_cracks, 7);
  EXPECT_EQ(m.back.radial_cracks, 11);
  // The ring walk resolves the radius to a spacing.
  EXPECT_NEAR(m.front.hole_radius, 0.010, 1.0e-3);
  EXPECT_NEAR(m.back.hole_radius, 0.015, 1.0e-3);
  EXPECT_THROW(post::measure_impact(dir / "nothing", opt), InputError);
  opt.projectile = "bullet";
  EXPECT_THROW(post::measure_impact(dir, opt), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace peridot
