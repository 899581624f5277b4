// `peridot post compare` (post/compare.*): run folders written here (serial .vtu frames, or a
// distributed run's pieces and .pvtu index, nodes in any order) compare equal when their data
// are, and every kind of difference is found and named; the binary's exit status is 0, 1 or 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "peridot/core/error.hpp"
#include "peridot/output/history.hpp"
#include "peridot/output/vtu.hpp"
#include "peridot/post/compare.hpp"

namespace fs = std::filesystem;
using namespace peridot;

namespace {

// A run's output, nodes in id order: per frame, points, displacement, damage, block and id.
struct Output {
  std::vector<double> times;
  std::vector<std::vector<double>> x, u, dmg;
  std::vector<std::vector<std::int32_t>> blk;
  std::vector<std::vector<std::int64_t>> id;
  std::vector<std::string> columns = {"step", "time", "kinetic_energy", "broken_bonds"};
  std::vector<std::vector<double>> history;
};

Output make_run(std::size_t n = 40, std::size_t frames = 3) {
  Output r;
  for (std::size_t k = 0; k < frames; ++k) {
    r.times.push_back(1.0e-6 * static_cast<double>(k) / 3.0);
    std::vector<double> x(3 * n), u(3 * n), dmg(n);
    std::vector<std::int32_t> blk(n);
    std::vector<std::int64_t> id(n);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t c = 0; c < 3; ++c) {
        x[3 * i + c] = 1.0e-3 * static_cast<double>(i + c) / 7.0;
        u[3 * i + c] = std::sin(static_cast<double>(i * 3 + c + 11 * k)) * 1.0e-6;
      }
      dmg[i] = static_cast<double>((i * 5 + k) % 9) / 9.0;
      blk[i] = static_cast<std::int32_t>(i % 2);
      id[i] = 3 * static_cast<std::int64_t>(i) + 5;  // not the positions
    }
    r.x.push_back(x);
    r.u.push_back(u);
    r.dmg.push_back(dmg);
    r.blk.push_back(blk);
    r.id.push_back(id);
  }
  for (int s = 0; s <= 40; s += 10)
    r.history.push_back({static_cast<double>(s), 2.5e-8 * s, 0.1 / (1.0 + s), 2.0 * s});
  return r;
}

// Writes the run to dir: serial .vtu frames (pieces = 0) or `pieces` pieces and a .pvtu per
// frame, with the nodes shuffled (a different order in each frame) unless seed = 0.
void write_run(const fs::path& dir, const Output& r, int pieces = 0, unsigned seed = 0) {
  fs::remove_all(dir);
  fs::create_directories(dir / "fields");
  output::PvdWriter pvd(dir / "fields.pvd");
  for (std::size_t k = 0; k < r.times.size(); ++k) {
    const std::size_t n = r.id[k].size();
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    if (seed) std::shuffle(order.begin(), order.end(), std::mt19937(seed + k));
    std::vector<double> x(3 * n), u(3 * n), dmg(n);
    std::vector<std::int32_t> blk(n);
    std::vector<std::int64_t> id(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = order[i];
      for (std::size_t c = 0; c < 3; ++c) {
        x[3 * i + c] = r.x[k][3 * j + c];
        u[3 * i + c] = r.u[k][3 * j + c];
      }
      dmg[i] = r.dmg[k][j];
      blk[i] = r.blk[k][j];
      id[i] = r.id[k][j];
    }
    auto arrays = [&](std::size_t b) -> std::vector<output::PointArray> {
      return {{"displacement", 3, u.data() + 3 * b},
              {"damage", 1, dmg.data() + b},
              {"block", 1, blk.data() + b},
              {"id", 1, id.data() + b}};
    };
    const std::string stem = "step_" + std::to_string(10 * k);
    if (pieces == 0) {
      output::write_vtu(dir / "fields" / (stem + ".vtu"), n, x.data(), arrays(0));
      pvd.add(r.times[k], "fields/" + stem + ".vtu");
      continue;
    }
    std::vector<std::string> names;
    for (int p = 0; p < pieces; ++p) {
      const std::size_t b = n * static_cast<std::size_t>(p) / static_cast<std::size_t>(pieces);
      const std::size_t e = n * static_cast<std::size_t>(p + 1) / static_cast<std::size_t>(pieces);
      names.push_back(stem + "_p" + std::to_string(p) + ".vtu");
      output::write_vtu(dir / "fields" / names.back(), e - b, x.data() + 3 * b, arrays(b));
    }
    output::write_pvtu(dir / "fields" / (stem + ".pvtu"), arrays(0), names);
    pvd.add(r.times[k], "fields/" + stem + ".pvtu");
  }
  output::HistoryWriter h(dir / "history.csv", r.columns);
  for (const auto& row : r.history) h.row(row);
}

double flip_last_bit(double v) {
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(v) ^ 1u);
}

class CompareTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           (std::string("peridot_compare_") +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    a_ = dir_ / "a";
    b_ = dir_ / "b";
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::string> diff(double tolerance = 0) const {
    return post::compare_runs(a_, b_, {tolerance}).differences;
  }
  // The binary's exit status and what it printed.
  int cli(const std::string& args, std::string* out = nullptr) const {
    const fs::path log = dir_ / "cli.txt";
    const std::string cmd =
        std::string(PERIDOT_BINARY) + " post compare " + args + " > " + log.string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    std::ifstream in(log);
    if (out) *out = std::string(std::istreambuf_iterator<char>(in), {});
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string ab() const { return a_.string() + " " + b_.string(); }

  fs::path dir_, a_, b_;
};

bool has_line(const std::vector<std::string>& lines, const std::string& start,
              const std::string& part = "") {
  return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) {
    return l.rfind(start, 0) == 0 && l.find(part) != std::string::npos;
  });
}

}  // namespace

TEST_F(CompareTest, IdenticalRunsAreEqual) {
  const Output r = make_run();
  write_run(a_, r);
  write_run(b_, r);
  const auto c = post::compare_runs(a_, b_);
  EXPECT_TRUE(c.equal()) << ::testing::PrintToString(c.differences);
  EXPECT_EQ(c.frames, 3u);
  EXPECT_EQ(c.nodes, 40u);
  EXPECT_EQ(c.arrays, 4u);
  EXPECT_EQ(c.history_rows, 5u);
  EXPECT_EQ(c.history_columns, 4u);
  std::string out;
  EXPECT_EQ(cli(ab(), &out), 0) << out;
  EXPECT_NE(out.find("are identical: 3 frames (40 nodes, 4 arrays), 5 history rows (4 columns)"),
            std::string::npos)
      << out;
}

TEST_F(CompareTest, NodesReorderedAndSplitIntoPiecesAreEqual) {
  // A serial run against the same data in another node order, and as 3 pieces of a
  // distributed run (shuffled too): what runs on 1 and 3 ranks write.
  const Output r = make_run();
  write_run(a_, r);
  write_run(b_, r, 0, 7);
  EXPECT_TRUE(diff().empty()) << ::testing::PrintToString(diff());
  write_run(b_, r, 3, 9);
  ASSERT_TRUE(fs::exists(b_ / "fields/step_20_p2.vtu"));
  EXPECT_TRUE(diff().empty()) << ::testing::PrintToString(diff());
  EXPECT_EQ(cli(ab()), 0);
  // And the order does matter when a value moves to another node.
  Output s = r;
  std::swap(s.dmg[1][3], s.dmg[1][4]);
  ASSERT_NE(s.dmg[1][3], s.dmg[1][4]);
  write_run(b_, s, 3, 9);
  EXPECT_TRUE(has_line(diff(), "damage: max |a-b|", "; 2 values differ in 1 frame"))
      << ::testing::PrintToString(diff());
}

TEST_F(CompareTest, OneBitIsADifferenceNamingTheArrayFrameAndNode) {
  const Output r = make_run();
  write_run(a_, r);
  Output s = r;
  s.dmg[2][17] = flip_last_bit(r.dmg[2][17]);  // node id 3 * 17 + 5 = 56
  write_run(b_, s, 2, 3);
  const auto d = diff();
  ASSERT_EQ(d.size(), 1u) << ::testing::PrintToString(d);
  EXPECT_EQ(d[0].rfind("damage: max |a-b| = ", 0), 0u) << d[0];
  EXPECT_NE(d[0].find("at frame 2 (t = 6.66667e-07), id 56"), std::string::npos) << d[0];
  EXPECT_NE(d[0].find("1 value differs in 1 frame"), std::string::npos) << d[0];
  std::string out;
  EXPECT_EQ(cli(ab(), &out), 1) << out;
  EXPECT_NE(out.find("damage: max |a-b|"), std::string::npos) << out;
  EXPECT_NE(out.find("differ: 1 difference"), std::string::npos) << out;
  // Within a tolerance it is equal.
  EXPECT_TRUE(diff(1e-12).empty());
  EXPECT_EQ(cli(ab() + " --tolerance 1e-12", &out), 0) << out;
  EXPECT_NE(out.find("are equal within 1e-12"), std::string::npos) << out;

  // A component of a vector, a point, an integer array.
  s = r;
  s.u[0][3 * 4 + 2] += 1e-9;
  s.x[1][3 * 5 + 1] = flip_last_bit(s.x[1][3 * 5 + 1]);
  s.blk[2][6] = 7;
  write_run(b_, s);
  const auto e = diff();
  EXPECT_EQ(e.size(), 3u) << ::testing::PrintToString(e);
  EXPECT_TRUE(has_line(e, "displacement: max |a-b| = 1e-09 at frame 0", "id 17, component 2"));
  EXPECT_TRUE(has_line(e, "points: max |a-b|", "frame 1 (t = 3.33333e-07), id 20, component 1"));
  EXPECT_TRUE(has_line(e, "block: max |a-b| = 7 at frame 2", "id 23 (A 0, B 7)"));
}

TEST_F(CompareTest, HistoryValuesAndColumnsAreCompared) {
  const Output r = make_run();
  write_run(a_, r);
  Output s = r;
  s.history[3][2] = flip_last_bit(s.history[3][2]);
  write_run(b_, s);
  auto d = diff();
  ASSERT_EQ(d.size(), 1u) << ::testing::PrintToString(d);
  EXPECT_TRUE(has_line(d, "history kinetic_energy: max |a-b| = ", "at row 3 (step 30)")) << d[0];
  EXPECT_EQ(cli(ab()), 1);

  // A row more, another column.
  s = r;
  s.history.push_back({50, 1e-6, 0, 0});
  s.columns[3] = "contact_energy";
  write_run(b_, s);
  d = diff();
  EXPECT_TRUE(has_line(d, "history.csv: 5 rows in A, 6 in B")) << ::testing::PrintToString(d);
  EXPECT_TRUE(
      has_line(d, "history.csv: columns only in A: (broken_bonds), only in B: (contact_energy)"))
      << ::testing::PrintToString(d);
  EXPECT_EQ(d.size(), 2u) << ::testing::PrintToString(d);
}

TEST_F(CompareTest, StructuralDifferencesAreReported) {
  const Output r = make_run();
  write_run(a_, r);

  // A frame more, and another time.
  Output s = make_run(40, 4);
  s.times[1] = flip_last_bit(s.times[1]);
  write_run(b_, s);
  auto d = diff();
  EXPECT_TRUE(has_line(d, "frames: 3 in A, 4 in B")) << ::testing::PrintToString(d);
  EXPECT_TRUE(has_line(d, "frame times: max |a-b|", "at frame 1")) << ::testing::PrintToString(d);
  EXPECT_EQ(d.size(), 2u) << ::testing::PrintToString(d);

  // A node missing, another id.
  s = r;
  s.id[1].pop_back();
  s.x[1].resize(3 * 39);
  s.u[1].resize(3 * 39);
  s.dmg[1].pop_back();
  s.blk[1].pop_back();
  s.id[2][0] = 1000;
  write_run(b_, s, 2, 1);
  d = diff();
  EXPECT_TRUE(
      has_line(d, "frame 1: node ids differ: 1 only in A (the first id 122), 0 only in B (39"))
      << ::testing::PrintToString(d);
  EXPECT_TRUE(has_line(d,
                       "frame 2: node ids differ: 1 only in A (the first id 5), 1 only in B "
                       "(the first id 1000) (39 in both are compared)"))
      << ::testing::PrintToString(d);
  EXPECT_EQ(d.size(), 2u) << ::testing::PrintToString(d);

  // An array in only one run.
  fs::remove_all(b_);
  fs::create_directories(b_ / "fields");
  fs::copy(a_ / "history.csv", b_ / "history.csv");
  output::PvdWriter pvd(b_ / "fields.pvd");
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string f = "fields/f" + std::to_string(k) + ".vtu";
    std::vector<double> v(3 * 40, 0.0);
    output::write_vtu(b_ / f, 40, r.x[k].data(),
                      {{"displacement", 3, r.u[k].data()},
                       {"velocity", 3, v.data()},
                       {"block", 1, r.blk[k].data()},
                       {"id", 1, r.id[k].data()}});
    pvd.add(r.times[k], f);
  }
  d = diff();
  EXPECT_TRUE(has_line(d, "damage: only in A")) << ::testing::PrintToString(d);
  EXPECT_TRUE(has_line(d, "velocity: only in B")) << ::testing::PrintToString(d);
  EXPECT_EQ(d.size(), 2u) << ::testing::PrintToString(d);
}

TEST_F(CompareTest, NanEqualsNanAndSignedZerosDiffer) {
  Output r = make_run();
  r.dmg[0][2] = NAN;
  r.u[1][0] = 0.0;
  r.history[1][2] = NAN;
  write_run(a_, r);
  write_run(b_, r, 2, 5);
  EXPECT_TRUE(diff().empty()) << ::testing::PrintToString(diff());
  Output s = r;
  s.u[1][0] = -0.0;
  s.history[1][2] = 1.0;
  write_run(b_, s);
  const auto d = diff();
  EXPECT_TRUE(
      has_line(d, "displacement: max |a-b| = 0 at frame 1", "id 5, component 0 (A 0, B -0)"))
      << ::testing::PrintToString(d);
  EXPECT_TRUE(
      has_line(d, "history kinetic_energy: max |a-b| = inf at row 1 (step 10) (A nan, B 1)"))
      << ::testing::PrintToString(d);
  EXPECT_EQ(d.size(), 2u);
  // With a tolerance, +0 and -0 are equal; NaN and a number never are.
  EXPECT_EQ(diff(1.0).size(), 1u);
}

TEST_F(CompareTest, InputErrorsExitWithStatus2) {
  const Output r = make_run();
  write_run(a_, r);
  std::string out;
  EXPECT_EQ(cli(a_.string() + " " + (dir_ / "nope").string(), &out), 2);
  EXPECT_NE(out.find("run B '" + (dir_ / "nope").string() + "' is not a folder"), std::string::npos)
      << out;
  EXPECT_EQ(cli(a_.string(), &out), 2);  // a missing argument
  EXPECT_EQ(cli(ab() + " --tolerance -1", &out), 2);

  // No history.
  write_run(b_, r);
  fs::remove(b_ / "history.csv");
  EXPECT_EQ(cli(ab(), &out), 2);
  EXPECT_NE(out.find("cannot open '" + (b_ / "history.csv").string() + "'"), std::string::npos)
      << out;
  // A history value that is not a number.
  std::ofstream(b_ / "history.csv") << "step,time\n0,0\n10,1e-7x\n";
  EXPECT_EQ(cli(ab(), &out), 2);
  EXPECT_NE(out.find("history.csv:3:4: '1e-7x' (column time) is not a number"), std::string::npos)
      << out;

  // A frame without ids, and one with an id twice.
  write_run(b_, r);
  std::vector<double> x(6, 0.0), d(2, 0.0);
  std::vector<std::int64_t> id = {5, 5};
  output::write_vtu(b_ / "fields/step_0.vtu", 2, x.data(), {{"damage", 1, d.data()}});
  EXPECT_THROW(post::compare_runs(a_, b_), InputError);
  EXPECT_EQ(cli(ab(), &out), 2);
  EXPECT_NE(out.find("no point array 'id'"), std::string::npos) << out;
  output::write_vtu(b_ / "fields/step_0.vtu", 2, x.data(), {{"id", 1, id.data()}});
  EXPECT_EQ(cli(ab(), &out), 2);
  EXPECT_NE(out.find("node id 5 appears more than once"), std::string::npos) << out;
}

TEST(CompareBinary, RunsOfTheBinaryOnOneAndTwoThreadsAreIdentical) {
  // Real output of `peridot run`: the compare reads its frames and history as written.
  const fs::path dir = fs::temp_directory_path() / "peridot_compare_binary";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string deck =
      R"(discretization: {spacing: 1.0e-3, horizon_factor: 3.015, jitter: 0.1, seed: 3}
blocks:
  - {name: plate, material: steel, shape: {box: {min: [0, 0, 0], max: [0.012, 0.008, 0.002]}}}
materials:
  steel: {model: pmb, density: 8000, youngs_modulus: 191.0e9, failure: {critical_stretch: 1.0e-3}}
initial_conditions:
  - {block: plate, velocity: [0, "V*(y-0.004)/0.004", 0]}
solver: {final_time: 3.0e-6}
output: {fields: {every: 10}, history: {every: 5}}
)";
  auto run = [&](const std::string& v, int threads, const std::string& out) {
    std::string text = deck;
    text.replace(text.find('V'), 1, v);
    std::ofstream(dir / "deck.yaml") << text;
    const std::string cmd = std::string(PERIDOT_BINARY) + " run " + (dir / "deck.yaml").string() +
                            " -q -t " + std::to_string(threads) + " -o " + (dir / out).string();
    return std::system(cmd.c_str());
  };
  ASSERT_EQ(run("30", 1, "t1"), 0);
  ASSERT_EQ(run("30", 2, "t2"), 0);
  ASSERT_EQ(run("30.001", 1, "v"), 0);
  const auto c = post::compare_runs(dir / "t1", dir / "t2");
  EXPECT_TRUE(c.equal()) << ::testing::PrintToString(c.differences);
  EXPECT_GE(c.frames, 2u);
  EXPECT_EQ(c.nodes, 192u);
  EXPECT_GE(c.arrays, 8u);
  EXPECT_GE(c.history_rows, 3u);
  EXPECT_GE(c.history_columns, 7u);
  // A slightly faster start is found in the fields and in the history.
  const auto d = post::compare_runs(dir / "t1", dir / "v").differences;
  for (const char* name : {"displacement: ", "velocity: ", "history kinetic_energy: "})
    EXPECT_TRUE(has_line(d, name)) << name << ::testing::PrintToString(d);
  EXPECT_FALSE(has_line(d, "points: ")) << ::testing::PrintToString(d);
  EXPECT_FALSE(has_line(d, "volume: ")) << ::testing::PrintToString(d);
  fs::remove_all(dir);
}
