// The binary end to end: 1 and 2 threads write identical fields and histories; the outputs
// have the documented names and columns.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

const char* kDeck =
    R"(discretization: {spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.1, seed: 5}
blocks:
  - {name: plate, material: steel, shape: {box: {min: [0, 0, 0], max: [0.04, 0.02, 0.004]}}}
materials:
  steel: {model: pmb, density: 8000, youngs_modulus: 191.0e9, failure: {fracture_energy: 2000}}
precracks:
  - {rectangle: {corner: [0, 0.01, -1], edge1: [0.015, 0, 0], edge2: [0, 0, 3]}}
node_sets:
  impact: {block: plate, box: {min: [0, 0.005, 0], max: [0.002, 0.015, 0.004]}}
initial_conditions:
  - {node_set: impact, velocity: [30, 0, 0]}
boundary_conditions:
  - {node_set: impact, velocity: {x: "30"}}
solver: {final_time: 6.0e-6}
output: {fields: {every: 10}, history: {every: 5}}
)";

// An LPS plate with thermal load, bond weights (linear influence, partial volumes) and failure:
// the state-based kernels' two passes and the options' code paths.
const char* kLpsDeck =
    R"yaml(discretization: {spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.1, partial_volume: linear}
blocks:
  - {name: plate, material: m, shape: {box: {min: [0, 0, 0], max: [0.03, 0.02, 0.004]}}}
materials:
  m: {model: lps, density: 2440, youngs_modulus: 72.0e9, poissons_ratio: 0.22,
      influence_function: linear, thermal_expansion: 1.0e-5, failure: {critical_stretch: 2.0e-3}}
precracks:
  - {rectangle: {corner: [0, 0.01, -1], edge1: [0.01, 0, 0], edge2: [0, 0, 3]}}
initial_conditions:
  - {block: plate, velocity: [0, "2e3*(y-0.01)", 0]}
boundary_conditions:
  - {block: plate, temperature_change: "50*x/0.03"}
solver: {final_time: 4.0e-6}
output: {fields: {every: 10}, history: {every: 5}}
)yaml";

// A correspondence plate (J2 plasticity, Peridigm's hourglass control, bond failure at a
// pre-crack tip, jitter) bonded to a PMB tab: the three passes, the per-node history and the
// springs between blocks (Silling's control: MaterialInterface).
const char* kCorrespondenceDeck =
    R"yaml(discretization: {spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.1}
blocks:
  - {name: plate, material: metal, shape: {box: {min: [0, 0, 0], max: [0.02, 0.012, 0.004]}}}
  - {name: tab, material: glass, shape: {box: {min: [0.02, 0, 0], max: [0.025, 0.012, 0.004]}}}
materials:
  metal: {model: correspondence, density: 7800, youngs_modulus: 200.0e9, poissons_ratio: 0.3,
          classical: {model: j2_plastic, yield_stress: 3.0e8, hardening_modulus: 2.0e9},
          zero_energy_control: {form: peridigm, coefficient: 50}, failure: {critical_stretch: 0.01}}
  glass: {model: pmb, density: 2440, youngs_modulus: 72.0e9, failure: {critical_stretch: 0.004}}
precracks:
  - {rectangle: {corner: [0, 0.006, -1], edge1: [0.008, 0, 0], edge2: [0, 0, 3]}}
initial_conditions:
  - {block: plate, velocity: [0, "6e3*(y-0.006)", 0]}
solver: {final_time: 3.0e-6}
output: {fields: {every: 10}, history: {every: 5}}
)yaml";

int run(const fs::path& deck, const fs::path& out, int threads) {
  const std::string cmd = std::string(PERIDOT_BINARY) + " run " + deck.string() + " -o " +
                          out.string() + " -q --threads " + std::to_string(threads);
  return std::system(cmd.c_str());
}

}  // namespace

TEST(Regression, OneAndTwoThreadsWriteIdenticalOutputs) {
  const fs::path dir = fs::temp_directory_path() / "peridot_threads_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path deck = dir / "deck.yaml";
  std::ofstream(deck) << kDeck;
  ASSERT_EQ(run(deck, dir / "t1", 1), 0);
  ASSERT_EQ(run(deck, dir / "t2", 2), 0);

  // The run breaks bonds (so failure is exercised), and reports two threads in run.json.
  EXPECT_NE(slurp(dir / "t2" / "run.json").find("\"threads\": 2"), std::string::npos);
  std::size_t frames = 0;
  for (const auto& e : fs::directory_iterator(dir / "t1" / "fields")) {
    const std::string a = slurp(e.path());
    const std::string b = slurp(dir / "t2" / "fields" / e.path().filename());
    ASSERT_FALSE(a.empty());
    EXPECT_TRUE(a == b) << e.path().filename() << " differs between 1 and 2 threads";
    ++frames;
  }
  EXPECT_GE(frames, 3u);
  const std::string h1 = slurp(dir / "t1" / "history.csv");
  EXPECT_EQ(h1, slurp(dir / "t2" / "history.csv"));
  EXPECT_EQ(slurp(dir / "t1" / "fields.pvd"), slurp(dir / "t2" / "fields.pvd"));

  // Documented columns.
  const std::string header = h1.substr(0, h1.find('\n'));
  EXPECT_EQ(header.rfind("step,time,kinetic_energy,strain_energy,dissipated_energy,"
                         "external_work,broken_bonds,impact_force_x,impact_force_y,"
                         "impact_force_z,impact_disp_x,impact_disp_y,impact_disp_z",
                         0),
            0u)
      << header;
  // Bonds broke during the run.
  std::istringstream rows(h1);
  std::string line, last;
  while (std::getline(rows, line))
    if (!line.empty()) last = line;
  std::vector<std::string> cells;
  std::stringstream ls(last);
  for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
  ASSERT_GE(cells.size(), 7u);
  EXPECT_GT(std::stod(cells[6]), 0.0) << "no bond broke: the test does not exercise failure";

  // run.json and log.txt are there; the log has the resolved deck with defaults filled in.
  const std::string log = slurp(dir / "t1" / "log.txt");
  EXPECT_NE(log.find("resolved deck"), std::string::npos);
  EXPECT_NE(log.find("safety_factor: 0.8"), std::string::npos);
  for (const char* key :
       {"\"nodes\"", "\"bonds\"", "\"time_step\"", "\"steps\"", "\"setup_seconds\"",
        "\"loop_seconds\"", "\"wall_seconds\"", "\"bond_updates_per_second\"",
        "\"peak_memory_bytes\"", "\"threads\"", "\"version\""})
    EXPECT_NE(slurp(dir / "t1" / "run.json").find(key), std::string::npos) << key;
  fs::remove_all(dir);
}

namespace {
// Runs deck on 1 and 2 threads in a fresh folder under the temporary directory and expects
// byte-identical frames (at least min_frames, each holding the named fields) and history. The
// last history row, split at its commas, goes to last_row.
void expect_same_outputs_on_one_and_two_threads(const std::string& name, const char* deck_text,
                                                const std::vector<std::string>& fields,
                                                std::size_t min_frames,
                                                std::vector<std::string>& last_row) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path deck = dir / "deck.yaml";
  std::ofstream(deck) << deck_text;
  ASSERT_EQ(run(deck, dir / "t1", 1), 0);
  ASSERT_EQ(run(deck, dir / "t2", 2), 0);
  std::size_t frames = 0;
  for (const auto& e : fs::directory_iterator(dir / "t1" / "fields")) {
    const std::string a = slurp(e.path());
    EXPECT_TRUE(a == slurp(dir / "t2" / "fields" / e.path().filename()))
        << e.path().filename() << " differs between 1 and 2 threads";
    for (const auto& field : fields)
      EXPECT_NE(a.find("Name=\"" + field + "\""), std::string::npos) << field;
    ++frames;
  }
  EXPECT_GE(frames, min_frames);
  const std::string h1 = slurp(dir / "t1" / "history.csv");
  EXPECT_EQ(h1, slurp(dir / "t2" / "history.csv"));
  const std::string last = h1.substr(h1.rfind('\n', h1.size() - 2) + 1);
  std::stringstream ls(last);
  last_row.clear();
  for (std::string c; std::getline(ls, c, ',');) last_row.push_back(c);
  fs::remove_all(dir);
}
}  // namespace

TEST(Regression, LpsOneAndTwoThreadsWriteIdenticalOutputs) {
  std::vector<std::string> cells;
  expect_same_outputs_on_one_and_two_threads("peridot_threads_lps_test", kLpsDeck, {"dilatation"},
                                             2, cells);
  // Bonds broke: failure is exercised.
  ASSERT_GE(cells.size(), 7u);
  EXPECT_GT(std::stod(cells[6]), 0.0);
}

TEST(Regression, CorrespondenceOneAndTwoThreadsWriteIdenticalOutputs) {
  std::vector<std::string> cells;
  expect_same_outputs_on_one_and_two_threads(
      "peridot_threads_correspondence_test", kCorrespondenceDeck,
      {"stress", "von_mises_stress", "plastic_strain", "node_failure"}, 3, cells);
  // Bonds of the correspondence block broke (plate_broken_bonds, column 8), and plastic work was
  // dissipated (dissipated_energy, column 5).
  ASSERT_GE(cells.size(), 8u);
  EXPECT_GT(std::stod(cells[7]), 0.0);
  EXPECT_GT(std::stod(cells[4]), 0.0);
}
