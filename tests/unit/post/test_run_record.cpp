// post/run_record.cpp: run.json's record of the model, which `peridot post` reads instead of the
// deck. A run writes it (blocks, pre-cracks, node sets, resolved); post reads it back; a
// run.json without it (an older Peridot's) is refused naming the missing key.
#include "peridot/post/run_record.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "peridot/config/config.hpp"
#include "peridot/core/error.hpp"
#include "peridot/post/cracks.hpp"
#include "peridot/post/impact.hpp"
#include "peridot/run/simulation.hpp"

namespace peridot {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("peridot-run-record-" + name + "-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A 2D plate with a notch (a segment) and a small block of its own spacing and horizon beside
// it, a node set on the plate: two explicit steps.
const char* kDeck = R"(
discretization: {dimension: 2, thickness: 0.002, spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: plate, material: glass, shape: {rectangle: {min: [0, 0], max: [0.03, 0.02]}}}
  - {name: tab, material: steel, spacing: 2.0e-3, horizon: 5.0e-3,
     shape: {rectangle: {min: [0.04, 0], max: [0.05, 0.01]}}}
materials:
  glass: {model: pmb, density: 2440, youngs_modulus: 72.0e9, failure: {critical_stretch: 0.01}}
  steel: {model: lps, density: 8000, youngs_modulus: 200.0e9, poissons_ratio: 0.3,
          failure: {critical_stretch: 0.02}}
precracks:
  - segment: {start: [0, 0.01], end: [0.012, 0.01]}
node_sets:
  left: {block: plate, rectangle: {min: [0, 0], max: [0.002, 0.02]}}
solver: {time_step: 1.0e-8, steps: 2}
output: {fields: {every: 1}}
)";

TEST(RunRecord, ARunWritesTheModelAndPostReadsItBack) {
  const fs::path dir = temp_dir("run");
  const config::Config cfg = config::parse_deck(kDeck, "record.yaml", dir);
  RunOptions opts;
  opts.quiet = true;
  opts.threads = 1;
  opts.output_dir = (dir / "out").string();
  ASSERT_EQ(run_config(cfg, opts), 0);
  const post::RunRecord r = post::read_run_record(dir / "out");
  EXPECT_EQ(r.dimension, 2);
  ASSERT_EQ(r.blocks.size(), 2u);
  EXPECT_EQ(r.blocks[0].name, "plate");
  EXPECT_EQ(r.blocks[0].material, "glass");
  EXPECT_EQ(r.blocks[0].model, "pmb");
  EXPECT_EQ(r.blocks[0].spacing, 1.0e-3);
  EXPECT_EQ(r.blocks[0].horizon, 3.015 * 1.0e-3);
  EXPECT_EQ(r.blocks[1].name, "tab");
  EXPECT_EQ(r.blocks[1].model, "lps");
  EXPECT_EQ(r.blocks[1].spacing, 2.0e-3);
  EXPECT_EQ(r.blocks[1].horizon, 5.0e-3);
  // Lattices of 30 x 20 and 5 x 5 points, their ids one range after the other.
  EXPECT_EQ(r.blocks[0].first, 0u);
  EXPECT_EQ(r.blocks[0].end, 600u);
  EXPECT_EQ(r.blocks[1].first, 600u);
  EXPECT_EQ(r.blocks[1].end, 625u);
  EXPECT_EQ(r.min_spacing(), 1.0e-3);
  EXPECT_EQ(r.max_horizon(), 5.0e-3);
  EXPECT_EQ(r.block_index("tab"), 1);
  EXPECT_THROW(r.block_index("rod"), InputError);
  // The segment as the rectangle through it, spanning z.
  ASSERT_EQ(r.precracks.size(), 1u);
  const double want[3][3] = {{0, 0.01, -1}, {0.012, 0, 0}, {0, 0, 2}};
  for (int e = 0; e < 3; ++e)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(r.precracks[0][e][c], want[e][c]) << e << " " << c;
  ASSERT_EQ(r.node_sets.size(), 1u);
  EXPECT_EQ(r.node_sets[0].name, "left");
  EXPECT_EQ(r.node_sets[0].blocks, std::vector<std::string>{"plate"});
  EXPECT_EQ(r.node_sets[0].nodes, 40u);  // 2 columns of 20
  // The materials as the deck gave them, and the plane (post jintegral's).
  ASSERT_TRUE(r.has_materials);
  ASSERT_EQ(r.materials.size(), 2u);
  const post::RunMaterial& glass = r.material("glass");
  EXPECT_EQ(glass.model, "pmb");
  EXPECT_EQ(glass.youngs_modulus, 72.0e9);
  EXPECT_FALSE(glass.poissons_ratio.has_value());
  EXPECT_EQ(glass.critical_stretch, 0.01);
  const post::RunMaterial& steel = r.material("steel");
  EXPECT_EQ(steel.model, "lps");
  EXPECT_EQ(steel.poissons_ratio, 0.3);
  EXPECT_EQ(steel.critical_stretch, 0.02);
  EXPECT_FALSE(r.plane_strain);
  EXPECT_EQ(r.thickness, 0.002);
  // The crack analysis takes its spacing, horizon and seed (the notch's tip) from the record.
  const post::CrackHistory h = post::analyze_output(dir / "out", post::CrackOptions{}, "all");
  EXPECT_EQ(h.horizon, 5.0e-3);
  ASSERT_EQ(h.seeds.size(), 1u);
  EXPECT_EQ(h.seed_origin[0], "deck");
  EXPECT_NEAR(h.seeds[0].x, 0.012, 1.0e-3);
  EXPECT_NEAR(h.seeds[0].y, 0.01, 1.0e-3);
  // The same folder with an older run.json (no record of the model): the commands refuse it,
  // naming the key.
  std::ofstream(dir / "out" / "run.json") << R"({"status": "complete", "dimension": 2})";
  for (int command = 0; command < 2; ++command) {
    try {
      if (command == 0) {
        post::analyze_output(dir / "out", post::CrackOptions{}, "all");
      } else {
        post::ImpactOptions io;
        io.projectile = "tab";
        io.target = "plate";
        post::measure_impact(dir / "out", io);
      }
      ADD_FAILURE() << "command " << command << " read an older run.json";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("has no key 'blocks'"), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}

// An older run.json, with no record of the model: every reader of it names the missing key.
TEST(RunRecord, AnOlderRunJsonIsRefusedNamingTheMissingKey) {
  const fs::path dir = temp_dir("old");
  std::ofstream(dir / "run.json") << R"({"status": "complete", "dimension": 3, "nodes": 8})";
  auto expect_names = [&](const std::function<void()>& f, const std::string& key) {
    try {
      f();
      ADD_FAILURE() << "no error for the missing key " << key;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find((dir / "run.json").string()), std::string::npos) << what;
      EXPECT_NE(what.find("no key '" + key + "'"), std::string::npos) << what;
      EXPECT_NE(what.find("run its deck again"), std::string::npos) << what;
    }
  };
  expect_names([&] { post::read_run_record(dir); }, "blocks");
  std::ofstream(dir / "run.json") << R"({"dimension": 3, "blocks": [{"name": "a",
      "material": "m", "model": "pmb", "spacing": 0.001, "nodes": [0, 8]}]})";
  expect_names([&] { post::read_run_record(dir); }, "blocks[0].horizon");
  std::ofstream(dir / "run.json") << R"({"dimension": 3, "blocks": [{"name": "a",
      "material": "m", "model": "pmb", "spacing": 0.001, "horizon": 0.003, "nodes": [0, 8]}]})";
  expect_names([&] { post::read_run_record(dir); }, "precracks");
  // No run.json at all.
  fs::remove(dir / "run.json");
  try {
    post::read_run_record(dir);
    ADD_FAILURE() << "no error without run.json";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace peridot
