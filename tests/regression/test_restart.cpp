// Checkpoint and restart (run/checkpoint.hpp), with the real binary: a run continued from a
// checkpoint writes byte for byte the frames, fields.pvd and history.csv of the uninterrupted
// run (explicit and quasi-static, with failure, the Silling-Askari state, contact, surfaces,
// rigid bodies, materials' internal state, Newton's kept factorisation); a run stopped by
// SIGTERM leaves a checkpoint that --resume continues; a checkpoint of another deck, a damaged
// one and a time step that changed are refused; a checkpoint whose write fails leaves the
// previous one valid. Rank counts: tests/mpi/restart_ranks.sh.
#include <gtest/gtest.h>
#include <signal.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "binary.hpp"

namespace {

namespace fs = std::filesystem;
using peridot::test::finish;
using peridot::test::Result;
using peridot::test::run_peridot;
using peridot::test::RunLimits;
using peridot::test::slurp;
using peridot::test::start_peridot;

// The deck at path with its output section replaced: frames and history every few steps,
// checkpoints every `checkpoint` steps (0: none).
std::string with_output(const fs::path& path, long fields, long history, long checkpoint) {
  YAML::Node d = YAML::LoadFile(path.string());
  YAML::Node out(YAML::NodeType::Map);
  if (d["output"] && d["output"]["fragments"]) out["fragments"] = d["output"]["fragments"];
  out["fields"]["every"] = fields;
  out["history"]["every"] = history;
  if (checkpoint > 0) {
    out["checkpoint"]["every"] = checkpoint;
    out["checkpoint"]["keep"] = 100;
  }
  d["output"] = out;
  YAML::Emitter e;
  e << d;
  return e.c_str();
}

// Whether two files hold the same bytes (a binary frame's difference is not worth printing).
bool same_bytes(const fs::path& a, const fs::path& b) {
  return fs::exists(a) && fs::exists(b) && slurp(a) == slurp(b);
}

// The frames, fields.pvd and history.csv of b equal a's, byte for byte, and b has no others.
void expect_same_outputs(const fs::path& a, const fs::path& b) {
  EXPECT_EQ(slurp(a / "history.csv"), slurp(b / "history.csv")) << b;
  EXPECT_EQ(slurp(a / "fields.pvd"), slurp(b / "fields.pvd")) << b;
  if (fs::is_directory(a / "fragments")) {
    std::size_t tables = 0;
    for (const auto& e : fs::directory_iterator(a / "fragments")) {
      ++tables;
      EXPECT_EQ(slurp(e.path()), slurp(b / "fragments" / e.path().filename())) << e.path();
    }
    std::size_t in_b = 0;
    for (const auto& e : fs::directory_iterator(b / "fragments")) {
      (void)e;
      ++in_b;
    }
    EXPECT_EQ(tables, in_b);
  }
  std::size_t frames = 0;
  for (const auto& e : fs::directory_iterator(a / "fields")) {
    ++frames;
    EXPECT_TRUE(same_bytes(e.path(), b / "fields" / e.path().filename())) << e.path().filename();
  }
  std::size_t in_b = 0;
  for (const auto& e : fs::directory_iterator(b / "fields")) {
    (void)e;
    ++in_b;
  }
  EXPECT_EQ(frames, in_b) << "frames in " << b;
  EXPECT_GE(frames, 3u);
}

std::vector<fs::path> checkpoints(const fs::path& out) {
  std::vector<fs::path> c;
  if (!fs::is_directory(out / "checkpoints")) return c;
  for (const auto& e : fs::directory_iterator(out / "checkpoints")) c.push_back(e.path());
  std::sort(c.begin(), c.end());
  return c;
}

class Restart : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = std::make_unique<peridot::test::ScratchDir>("peridot-restart");
    dir_ = scratch_->path();
  }
  void TearDown() override { scratch_.reset(); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  // A second case in the same test: a folder of its own.
  void fresh_folder(const std::string& prefix) {
    scratch_ = std::make_unique<peridot::test::ScratchDir>(prefix);
    dir_ = scratch_->path();
  }
  Result run(const std::vector<std::string>& args, const RunLimits& limits = {}) {
    std::vector<std::string> all = {"run"};
    all.insert(all.end(), args.begin(), args.end());
    all.push_back("-q");
    return run_peridot(all, dir_, limits);
  }
  // Runs the deck whole (ref), then with checkpoints (ck), continues ck from its checkpoint
  // number `from` (0: the first) and compares. Returns the checkpoint it continued from.
  fs::path continue_and_compare(const fs::path& deck, long fields, long history, long every,
                                std::size_t from = 1) {
    const fs::path plain = write("plain.yaml", with_output(deck, fields, history, 0));
    const fs::path ck = write("ck.yaml", with_output(deck, fields, history, every));
    const Result r0 = run({plain.string(), "-o", (dir_ / "ref").string()});
    EXPECT_EQ(r0.status, 0) << r0.err;
    const Result r1 = run({ck.string(), "-o", (dir_ / "ck").string(), "-t", "1"});
    EXPECT_EQ(r1.status, 0) << r1.err;
    const auto found = checkpoints(dir_ / "ck");
    if (found.size() <= from) {
      ADD_FAILURE() << "only " << found.size() << " checkpoints";
      return {};
    }
    // Continued on another thread count than the run that wrote the checkpoint.
    const Result r2 = run(
        {ck.string(), "--restart", found[from].string(), "-o", (dir_ / "ck").string(), "-t", "2"});
    EXPECT_EQ(r2.status, 0) << r2.err;
    expect_same_outputs(dir_ / "ref", dir_ / "ck");
    return found[from];
  }
  std::unique_ptr<peridot::test::ScratchDir> scratch_;
  fs::path dir_;
};

const fs::path kMpiDecks = fs::path(PERIDOT_SOURCE_DIR) / "tests" / "mpi";

TEST_F(Restart, ExplicitWithFailureAndSillingAskariState) {
  // Per-node critical stretches that advance with every force evaluation, and the breaking
  // step's force: a restart that lost them would break other bonds.
  continue_and_compare(kMpiDecks / "silling_askari.yaml", 3, 1, 4);
}

TEST_F(Restart, ExplicitWithPrecrackAndLps) {
  continue_and_compare(kMpiDecks / "pmb_precrack.yaml", 4, 2, 5);
  fresh_folder("peridot-restart-lps");
  continue_and_compare(kMpiDecks / "lps_thermal.yaml", 4, 2, 5);
}

TEST_F(Restart, ExplicitWithContactSurfacesAndRigidBodies) {
  // An indenter and a wall (their work's trapezoid), a rigid cube (its momentum and rotation),
  // node-node contact (the candidate list is searched anew after the restart).
  continue_and_compare(kMpiDecks / "surfaces_rigid.yaml", 20, 5, 30, 2);
  fresh_folder("peridot-restart-contact");
  continue_and_compare(kMpiDecks / "contact.yaml", 5, 2, 6);
  // Coulomb friction on node pairs and surfaces: no state but its accumulated work.
  fresh_folder("peridot-restart-friction");
  continue_and_compare(kMpiDecks / "friction.yaml", 5, 2, 6);
}

TEST_F(Restart, ExplicitWithMaterialsInternalState) {
  // Plastic extensions, viscoelastic back extensions, micro-plastic and viscous bonds, and the
  // correspondence model's J2 plastic strain: history arrays of every kind.
  continue_and_compare(kMpiDecks / "materials.yaml", 4, 2, 5);
  fresh_folder("peridot-restart-corr");
  continue_and_compare(kMpiDecks / "correspondence.yaml", 4, 2, 5);
}

TEST_F(Restart, ExplicitWithFragments) {
  // A plate pulled into four pieces and dust: the fragment field, the tables in
  // fragments/ (later ones removed, then written again) and the history columns.
  continue_and_compare(kMpiDecks / "fragments.yaml", 3, 2, 7, 1);
}

TEST_F(Restart, QuasiStaticRelaxation) {
  continue_and_compare(kMpiDecks / "quasi_static.yaml", 1, 1, 1, 2);
}

TEST_F(Restart, QuasiStaticNewtonKeepsItsFactorisation) {
  // Newton keeps its LDLT factorisation across load steps while it converges fast: the
  // continued run computes it again at the state it was computed at, so that its iterates
  // and bonds are the uninterrupted run's.
  std::string deck = slurp(kMpiDecks / "quasi_static.yaml");
  const std::string from =
      "steps: 4, final_time: 1, method: relaxation, tolerance: 1.0e-4,\n"
      "         break_during_relaxation: 1.0e-3}";
  ASSERT_NE(deck.find(from), std::string::npos);
  deck.replace(deck.find(from), from.size(),
               "steps: 6, final_time: 1, method: newton, tolerance: 1.0e-8}");
  const fs::path p = write("newton.yaml", deck);
  continue_and_compare(p, 1, 1, 2);
}

// 200 nodes, `steps` steps; frames every 5000 (and at the end), history every step.
std::string long_deck(long steps) {
  return peridot::test::small_plate_deck(
      "{time_step: 1.0e-8, steps: " + std::to_string(steps) + "}", 5000);
}

TEST_F(Restart, SigtermLeavesACheckpointThatResumeContinues) {
  // The Silling-Askari plate for about 1100 steps: long enough to be stopped while it runs.
  std::string text = slurp(kMpiDecks / "silling_askari.yaml");
  text.replace(text.find("final_time: 5.0e-6"), 18, "final_time: 4.0e-4");
  text.replace(text.find("fields: {every: 20}, history: {every: 5}"), 40,
               "fields: {every: 200}, history: {every: 10}");
  const fs::path deck = write("long.yaml", text);
  const Result r0 = run({deck.string(), "-o", (dir_ / "ref").string(), "-t", "1"}, {600});
  ASSERT_EQ(r0.status, 0) << r0.err;
  const fs::path out = dir_ / "stopped";
  auto p = start_peridot({"run", deck.string(), "-o", out.string(), "-q", "-t", "1"}, dir_, {600});
  // Stopped once it has written some rows.
  for (int k = 0; k < 60000; ++k) {
    std::ifstream h(out / "history.csv");
    std::string l;
    int rows = 0;
    while (std::getline(h, l)) ++rows;
    if (rows > 20) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(p.pid, SIGTERM);
  const Result r1 = finish(p);
  ASSERT_EQ(r1.status, 130) << "the run ended before the signal: " << r1.err;
  const auto found = checkpoints(out);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NE(slurp(out / "log.txt").find("--resume"), std::string::npos);
  const Result r2 = run({deck.string(), "--resume", out.string(), "-t", "1"}, {600});
  ASSERT_EQ(r2.status, 0) << r2.err;
  // The stopped run's extra frame and row at its last step are gone; the rest is the same.
  EXPECT_EQ(slurp(dir_ / "ref" / "history.csv"), slurp(out / "history.csv"));
  EXPECT_EQ(slurp(dir_ / "ref" / "fields.pvd"), slurp(out / "fields.pvd"));
  for (const auto& e : fs::directory_iterator(dir_ / "ref" / "fields"))
    EXPECT_TRUE(same_bytes(e.path(), out / "fields" / e.path().filename())) << e.path();
  EXPECT_NE(slurp(out / "run.json").find("\"restarted_at_step\""), std::string::npos);
}

TEST_F(Restart, RefusesACheckpointOfAnotherDeck) {
  const fs::path deck = write("a.yaml", long_deck(20));
  std::string text = slurp(deck);
  const fs::path out = dir_ / "out";
  text.replace(text.find("output: {"), 9, "output: {checkpoint: {every: 10}, ");
  write("a.yaml", text);
  ASSERT_EQ(run({deck.string(), "-o", out.string()}).status, 0);
  const fs::path ck = checkpoints(out).at(0);
  std::string other = text;
  other.replace(other.find("191.0e9"), 7, "200.0e9");
  const fs::path b = write("b.yaml", other);
  const Result r = run({b.string(), "--restart", ck.string(), "-o", out.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is of another deck"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("materials.steel.youngs_modulus"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(ck.string()), std::string::npos) << r.err;
  // A time step given in the deck is physics; so is the one that a final time and a step
  // count set: a longer final time would take another one.
  std::string longer = text;
  longer.replace(longer.find("{time_step: 1.0e-8, steps: 20}"), 30,
                 "{final_time: 4.0e-7, steps: 20}");
  const Result r1 =
      run({write("c.yaml", longer).string(), "--restart", ck.string(), "-o", out.string()});
  EXPECT_EQ(r1.status, 2);
  EXPECT_NE(r1.err.find("solver.time_step"), std::string::npos) << r1.err;
  std::string by_count = longer;
  by_count.replace(by_count.find("final_time: 4.0e-7"), 18, "final_time: 2.0e-7");
  const fs::path out2 = dir_ / "out2";
  ASSERT_EQ(run({write("e.yaml", by_count).string(), "-o", out2.string()}).status, 0);
  const Result r2 = run({write("c.yaml", longer).string(), "--restart",
                         checkpoints(out2).at(0).string(), "-o", out2.string()});
  EXPECT_EQ(r2.status, 2);
  EXPECT_NE(r2.err.find("ran with time step"), std::string::npos) << r2.err;
  // Output settings and a longer run are allowed: 10 more steps, frames every 3.
  std::string more = text;
  more.replace(more.find("steps: 20}"), 10, "steps: 30}");
  more.replace(more.find("fields: {every: 5000}"), 21, "fields: {every: 3}");
  const Result r3 =
      run({write("d.yaml", more).string(), "--restart", ck.string(), "-o", out.string()});
  EXPECT_EQ(r3.status, 0) << r3.err;
  EXPECT_TRUE(fs::exists(out / "fields" / "step_00000030.vtu"));
  EXPECT_TRUE(fs::exists(out / "fields" / "step_00000012.vtu"));
  // A checkpoint that does not exist.
  const Result r4 = run({deck.string(), "--restart", (out / "nothing").string()});
  EXPECT_EQ(r4.status, 2);
  EXPECT_NE(r4.err.find("does not exist"), std::string::npos) << r4.err;
}

TEST_F(Restart, RefusesDamagedCheckpointsAndResumeSkipsThem) {
  std::string text = long_deck(30);
  text.replace(text.find("output: {"), 9, "output: {checkpoint: {every: 10}, ");
  const fs::path deck = write("a.yaml", text);
  const fs::path ref = dir_ / "ref", out = dir_ / "out";
  ASSERT_EQ(run({deck.string(), "-o", ref.string()}).status, 0);
  ASSERT_EQ(run({deck.string(), "-o", out.string()}).status, 0);
  const auto found = checkpoints(out);
  ASSERT_EQ(found.size(), 2u);  // steps 20 and 30 (keep: 2)
  // Truncated, a flipped byte in a dataset, not HDF5 at all.
  const std::string bytes = slurp(found[1]);
  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x5a);
  const std::vector<std::pair<std::string, std::string>> damaged = {
      {"truncated.h5", bytes.substr(0, bytes.size() / 3)},
      {"flipped.h5", flipped},
      {"text.h5", "not a checkpoint\n"}};
  for (const auto& [name, content] : damaged) {
    const fs::path p = write(name, content);
    const Result r = run({deck.string(), "--restart", p.string(), "-o", out.string()});
    EXPECT_EQ(r.status, 2) << name;
    EXPECT_NE(r.err.find(p.string()), std::string::npos) << r.err;
  }
  // --resume: the newest is damaged, the one before it continues.
  std::ofstream(found[1], std::ios::binary) << flipped;
  const Result r = run({deck.string(), "--resume", out.string()});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(slurp(out / "log.txt").find("skipping a checkpoint that cannot be read"),
            std::string::npos);
  EXPECT_EQ(slurp(ref / "history.csv"), slurp(out / "history.csv"));
}

TEST_F(Restart, AFailedCheckpointWriteLeavesThePreviousOneValid) {
  std::string text = long_deck(30);
  text.replace(text.find("output: {"), 9, "output: {checkpoint: {every: 10, keep: 5}, ");
  const fs::path deck = write("a.yaml", text);
  const fs::path ref = dir_ / "ref", out = dir_ / "out";
  ASSERT_EQ(run({deck.string(), "-o", ref.string()}).status, 0);
  const std::size_t size = fs::file_size(checkpoints(ref).at(0));
  // The disk fills halfway through the second checkpoint.
  const Result r = run({deck.string(), "-o", out.string()},
                       {120,
                        0,
                        {"PERIDOT_FAIL_WRITE_AFTER=" + std::to_string(size + size / 2),
                         "PERIDOT_FAIL_WRITE_PATH=/checkpoints/step_"}});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("step_00000020.h5.tmp"), std::string::npos) << r.err;
  EXPECT_NE(slurp(out / "run.json").find("\"failed\""), std::string::npos);
  const auto left = checkpoints(out);
  ASSERT_EQ(left.size(), 1u);  // step 10, and no temporary
  EXPECT_EQ(left[0].filename(), "step_00000010.h5");
  const Result r2 = run({deck.string(), "--resume", out.string()});
  EXPECT_EQ(r2.status, 0) << r2.err;
  EXPECT_EQ(slurp(ref / "history.csv"), slurp(out / "history.csv"));
}

TEST_F(Restart, CheckpointSectionErrors) {
  auto deck_with = [&](const std::string& ck) {
    std::string text = long_deck(20);
    text.replace(text.find("output: {"), 9, "output: {checkpoint: " + ck + ", ");
    return write("e.yaml", text);
  };
  const Result r1 = run({deck_with("{keep: 3}").string()});
  EXPECT_EQ(r1.status, 2);
  EXPECT_NE(r1.err.find("output.checkpoint.every"), std::string::npos) << r1.err;
  const Result r2 = run({deck_with("{every: 5, wall_minutes: -1}").string()});
  EXPECT_EQ(r2.status, 2);
  EXPECT_NE(r2.err.find("output.checkpoint.wall_minutes"), std::string::npos) << r2.err;
  const Result r3 = run({deck_with("{every: 5, evry: 3}").string()});
  EXPECT_EQ(r3.status, 2);
  EXPECT_NE(r3.err.find("evry"), std::string::npos) << r3.err;
}

}  // namespace
