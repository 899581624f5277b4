// Runs that fail loudly and outputs that survive faults, with the real binary (issue 19): a
// run whose state turns non-finite stops at that step with "status": "diverged", the same on
// any thread count; an output that cannot be written (a full disk, or the write-failure
// injection PERIDOT_FAIL_WRITE_AFTER) fails the run with exit status 1, run.json "failed" and
// the earlier frames intact; `peridot check` counts the bonds between blocks.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "binary.hpp"
#include "peridot/post/frames.hpp"

namespace {

namespace fs = std::filesystem;
using peridot::test::Result;
using peridot::test::run_peridot;
using peridot::test::RunLimits;
using peridot::test::slurp;

// 200 nodes of steel, moving apart ("x" m/s), no failure: bonds never break, so a time step
// above the stable one makes the motion grow until it overflows.
std::string plate_deck(const std::string& solver, long every = 5) {
  return peridot::test::small_plate_deck(solver, every);
}

class Trust : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = std::make_unique<peridot::test::ScratchDir>("peridot-trust");
    dir_ = scratch_->path();
  }
  void TearDown() override { scratch_.reset(); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  Result run(const std::string& deck, const fs::path& out, int threads,
             std::vector<std::string> env = {}) {
    RunLimits limits;
    limits.env = std::move(env);
    return run_peridot({"run", deck, "-o", out.string(), "-q", "-t", std::to_string(threads)}, dir_,
                       limits);
  }
  // The stable time step `peridot check` reports for a deck.
  double stable_time_step(const std::string& deck) {
    const Result r = run_peridot({"check", deck}, dir_);
    EXPECT_EQ(r.status, 0) << r.err;
    std::smatch m;
    const std::regex re("stable time step ([0-9.e+-]+) s");
    EXPECT_TRUE(std::regex_search(r.out, m, re)) << r.out;
    return m.empty() ? 0.0 : std::stod(m[1]);
  }
  std::unique_ptr<peridot::test::ScratchDir> scratch_;
  fs::path dir_;
};

bool all_finite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

// A time step 1000 times the stable one is refused; with allow_unstable_time_step it runs,
// and stops at the first step whose state is not finite, naming the node, on any number of
// threads the same.
TEST_F(Trust, UnstableRunStopsAsDivergedAtTheFirstBadNode) {
  const double dt =
      stable_time_step(write("probe.yaml", plate_deck("{time_step: 1.0e-9, steps: 1}")));
  ASSERT_GT(dt, 0);
  const std::string solver = fmt::format("{{time_step: {:.6g}, steps: 400", 1000 * dt);
  const Result refused =
      run_peridot({"check", write("refused.yaml", plate_deck(solver + "}"))}, dir_);
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_NE(refused.err.find("'solver.time_step': time_step"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("times the stable time step"), std::string::npos) << refused.err;

  const std::string deck =
      write("diverges.yaml", plate_deck(solver + ", allow_unstable_time_step: true}"));
  nlohmann::json first;
  std::string first_bad_frame;
  for (int threads : {1, 2}) {
    const fs::path out = dir_ / ("out" + std::to_string(threads));
    const Result r = run(deck, out, threads);
    ASSERT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("peridot: error: the run diverged at step "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("of block 'plate' at ("), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("likely causes: the time step"), std::string::npos) << r.err;
    const nlohmann::json j = nlohmann::json::parse(slurp(out / "run.json"));
    ASSERT_EQ(j["status"], "diverged") << j.dump(2);
    const auto& d = j["diverged"];
    const long step = d["step"];
    EXPECT_GT(step, 0);
    EXPECT_LT(step, 400);
    EXPECT_EQ(j["steps"], step);
    ASSERT_TRUE(d["node"].is_object()) << d.dump(2);
    EXPECT_EQ(d["node"]["block"], "plate");
    EXPECT_GE(d["node"]["id"].get<long>(), 0);
    EXPECT_LT(d["node"]["id"].get<long>(), 200);
    EXPECT_FALSE(d["likely_causes"].empty());
    // The bad frame and the last finite one are both there, and fields.pvd lists them.
    const std::string bad = fmt::format("fields/step_{:08}.vtu", step);
    ASSERT_TRUE(fs::exists(out / bad));
    ASSERT_TRUE(d["last_finite_frame"].is_object()) << d.dump(2);
    const long last = d["last_finite_frame"]["step"];
    EXPECT_LT(last, step);
    EXPECT_GE(last, step - 5) << "frames every 5 steps";
    const std::string pvd = slurp(out / "fields.pvd");
    EXPECT_NE(pvd.find(bad), std::string::npos) << pvd;
    const auto finite =
        peridot::post::read_frame(out / d["last_finite_frame"]["file"].get<std::string>());
    EXPECT_TRUE(all_finite(finite.doubles("displacement")));
    EXPECT_TRUE(all_finite(finite.doubles("velocity")));
    const auto broken = peridot::post::read_frame(out / bad);
    EXPECT_FALSE(all_finite(broken.doubles("velocity")) &&
                 all_finite(broken.doubles("displacement")));
    if (threads == 1) {
      first = d;
      first_bad_frame = slurp(out / bad);
    } else {
      EXPECT_EQ(d, first) << "the same step, node and causes on 1 and 2 threads";
      EXPECT_EQ(slurp(out / bad), first_bad_frame) << "the same bad frame, byte for byte";
    }
  }
}

// A quasi-static bar pulled by a body force of 1e300 N/m^3: the squares in the residual's norm
// overflow. Before, infinity within a tolerance of infinity passed every load step as
// converged in 0 iterations with a zero strain energy, and the run ended "complete". Now the
// relaxation runs, its state overflows, and the run stops as diverged at load step 1, naming
// the node, with quasi-static causes (not a time step).
TEST_F(Trust, QuasiStaticOverflowStopsAsDiverged) {
  std::string deck = slurp(fs::path(PERIDOT_SOURCE_DIR) / "tests" / "mpi" / "quasi_static.yaml");
  const std::string pull = R"(displacement: {x: "1.2e-4 * t", y: "0", z: "0"})";
  ASSERT_NE(deck.find(pull), std::string::npos);
  deck.replace(deck.find(pull), pull.size(), R"(body_force: {x: "1e300 * t", y: "0", z: "0"})");
  const fs::path out = dir_ / "out";
  const Result r = run(write("qs.yaml", deck), out, 1);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("the run diverged at step 1 (load parameter t = 0.25)"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("an equilibrium that does not exist"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("time step"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "run.json"));
  EXPECT_EQ(j["status"], "diverged") << j.dump(2);
  EXPECT_EQ(j["diverged"]["step"], 1);
  // No load step passes as converged: the history's converged column of step 1 is 0.
  const std::string hist = slurp(out / "history.csv");
  const std::size_t row = hist.find("\n1,");
  ASSERT_NE(row, std::string::npos) << hist;
  const std::string line = hist.substr(row + 1, hist.find('\n', row + 1) - row - 1);
  std::vector<std::string> cols;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
  ASSERT_GT(cols.size(), 8u);
  EXPECT_EQ(cols[8], "0") << line;
}

// A frame that cannot be written (the injection fails the write that crosses its budget, as a
// full disk does): exit status 1 naming the file, run.json "failed", the frames before it
// intact and identical to an undisturbed run's, no temporary left.
TEST_F(Trust, FrameWriteFailureFailsTheRunAndKeepsEarlierFrames) {
  const std::string deck = write("deck.yaml", plate_deck("{time_step: 1.0e-8, steps: 40}"));
  const fs::path clean = dir_ / "clean", faulty = dir_ / "faulty";
  ASSERT_EQ(run(deck, clean, 1).status, 0);
  const auto frame_bytes = fs::file_size(clean / "fields" / "step_00000000.vtu");
  const Result r =
      run(deck, faulty, 1, {"PERIDOT_FAIL_WRITE_AFTER=" + std::to_string(frame_bytes * 5 / 2)});
  ASSERT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("peridot: error: writing '" + (faulty / "fields").string()),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(faulty / "run.json"));
  EXPECT_EQ(j["status"], "failed");
  EXPECT_NE(j["error"].get<std::string>().find("No space left on device"), std::string::npos);
  // Every frame fields.pvd lists is whole, and the same bytes as the clean run's.
  const auto listed = peridot::post::read_pvd(faulty / "fields.pvd");
  ASSERT_GE(listed.size(), 1u);
  EXPECT_LT(listed.size(), 9u) << "the run stopped at the failure";
  for (const auto& f : listed) {
    const fs::path rel = fs::relative(f.file, faulty);
    EXPECT_EQ(slurp(faulty / rel), slurp(clean / rel)) << rel;
  }
  for (const auto& e : fs::recursive_directory_iterator(faulty))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  // history.csv ends with a whole row.
  const std::string h = slurp(faulty / "history.csv");
  ASSERT_FALSE(h.empty());
  EXPECT_EQ(h.back(), '\n');
}

// history.csv on a full disk (/dev/full): the run fails at once, naming it.
TEST_F(Trust, HistoryOnAFullDiskFailsTheRun) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::string deck = write("deck.yaml", plate_deck("{time_step: 1.0e-8, steps: 10}"));
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  fs::create_symlink("/dev/full", out / "history.csv");
  const Result r = run(deck, out, 1);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("writing '" + (out / "history.csv").string() +
                       "' failed: No space left on device"),
            std::string::npos)
      << r.err;
  EXPECT_NE(slurp(out / "run.json").find("\"status\": \"failed\""), std::string::npos);
  EXPECT_FALSE(fs::exists(out / ".peridot.lock"));
}

// check prints the bonds between every pair of blocks: two plates side by side are bonded
// across their interface, unless an unbonded interface removes those bonds.
TEST_F(Trust, CheckCountsTheBondsBetweenBlocks) {
  const std::string two = R"(discretization: {spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: left, material: steel, shape: {box: {min: [0, 0, 0], max: [0.01, 0.01, 0.002]}}}
  - {name: right, material: steel, shape: {box: {min: [0.01, 0, 0], max: [0.02, 0.01, 0.002]}}}
  - {name: far, material: steel, shape: {box: {min: [0.1, 0, 0], max: [0.11, 0.01, 0.002]}}}
materials:
  steel: {model: pmb, density: 8000, youngs_modulus: 191.0e9}
solver: {time_step: 1.0e-8, steps: 1}
)";
  const Result bonded = run_peridot({"check", write("two.yaml", two)}, dir_);
  ASSERT_EQ(bonded.status, 0) << bonded.err;
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(bonded.out, m, std::regex("bonds between blocks left and right: (\\d+)")))
      << bonded.out;
  EXPECT_GT(std::stol(m[1]), 0);
  EXPECT_NE(bonded.out.find("bonds between blocks left and far: 0"), std::string::npos);
  EXPECT_NE(bonded.out.find("bonds between blocks right and far: 0"), std::string::npos);
  const Result apart = run_peridot(
      {"check",
       write("apart.yaml", two + "interfaces:\n  - {blocks: [left, right], bonded: false}\n")},
      dir_);
  ASSERT_EQ(apart.status, 0) << apart.err;
  EXPECT_NE(apart.out.find("bonds between blocks left and right: 0"), std::string::npos)
      << apart.out;
}

}  // namespace
