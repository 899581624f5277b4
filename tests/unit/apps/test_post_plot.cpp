// `peridot post plot` (apps/peridot/post_plot.cpp, python/peridot/plot.py): on two real runs
// of a plate moving apart it draws a PNG of the requested panels, and what it drew (--csv) is
// the runs' history.csv columns value for value, negated where asked, against the column asked
// for; patterns expand to their columns; the defaults draw the energies; bad columns, folders
// and axes exit 2 naming the file and the column.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>

#include "../../regression/binary.hpp"

namespace peridot {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

// A CSV as its header and rows of text cells.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& name) const {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) return c;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

Table read_csv(const fs::path& path) {
  std::ifstream in(path);
  Table t;
  std::string line;
  if (std::getline(in, line)) t.header = split(line);
  while (std::getline(in, line))
    if (!line.empty()) t.rows.push_back(split(line));
  return t;
}

// The PNG's signature and its IHDR's width and height.
bool png_size(const fs::path& path, std::uint32_t& w, std::uint32_t& h) {
  const std::string s = test::slurp(path);
  if (s.size() < 24 || s.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || s.compare(12, 4, "IHDR") != 0)
    return false;
  auto be = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(s[at + k]);
    return v;
  };
  w = be(16);
  h = be(20);
  return true;
}

class PostPlot : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::make_unique<test::ScratchDir>("peridot-post-plot");
    // Two runs of the plate moving apart (x m/s), the second faster: history every step.
    for (const auto& [name, speed] : {std::pair{"slow", "x"}, std::pair{"fast", "3*x"}}) {
      std::string deck = test::small_plate_deck("{time_step: 1.0e-8, steps: 20}");
      deck.replace(deck.find("[\"x\", 0, 0]"), 11, std::string("[\"") + speed + "\", 0, 0]");
      std::ofstream(dir_->path() / (std::string(name) + ".yaml")) << deck;
      const auto r =
          test::run_peridot({"run", std::string(name) + ".yaml", "-q", "-o", name}, dir_->path());
      ASSERT_EQ(r.status, 0) << r.err;
    }
  }
  fs::path at(const std::string& p) const { return dir_->path() / p; }
  std::unique_ptr<test::ScratchDir> dir_;
};

TEST_F(PostPlot, DrawsWhatTheHistoriesHold) {
  const auto r = test::run_peridot(
      {"post", "plot", "slow", "fast", "--columns", "kinetic_energy,-strain_energy", "--columns",
       "*_energy", "--x", "time", "-o", "p.png", "--csv", "p.csv"},
      dir_->path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("p.png"), std::string::npos) << r.out;
  std::uint32_t w = 0, h = 0;
  ASSERT_TRUE(png_size(at("p.png"), w, h));
  EXPECT_GT(w, 400u);
  EXPECT_GT(h, 400u);

  const Table drawn = read_csv(at("p.csv"));
  ASSERT_GE(drawn.header.size(), 4u);
  EXPECT_EQ(drawn.header[0], "run");
  EXPECT_EQ(drawn.header[1], "time");
  EXPECT_EQ(drawn.header[2], "kinetic_energy");
  EXPECT_EQ(drawn.header[3], "-strain_energy");
  std::map<std::string, Table> hist{{"slow", read_csv(at("slow/history.csv"))},
                                    {"fast", read_csv(at("fast/history.csv"))}};
  // The pattern expands to every energy column of the history, in its order.
  std::vector<std::string> energies;
  for (const auto& c : hist["slow"].header)
    if (c.size() > 7 && c.compare(c.size() - 7, 7, "_energy") == 0) energies.push_back(c);
  ASSERT_GE(energies.size(), 2u);
  for (const auto& e : energies)
    EXPECT_NE(std::find(drawn.header.begin(), drawn.header.end(), e), drawn.header.end()) << e;

  std::map<std::string, std::size_t> row_of{{"slow", 0}, {"fast", 0}};
  for (const auto& row : drawn.rows) {
    ASSERT_TRUE(hist.count(row[0])) << row[0];
    const Table& t = hist[row[0]];
    const std::size_t i = row_of[row[0]]++;
    ASSERT_LT(i, t.rows.size());
    EXPECT_EQ(std::stod(row[1]), std::stod(t.rows[i][t.col("time")]));
    EXPECT_EQ(std::stod(row[2]), std::stod(t.rows[i][t.col("kinetic_energy")]));
    EXPECT_EQ(std::stod(row[3]), -std::stod(t.rows[i][t.col("strain_energy")]));
    for (const auto& e : energies)
      EXPECT_EQ(std::stod(row[drawn.col(e)]), std::stod(t.rows[i][t.col(e)])) << e;
  }
  EXPECT_EQ(row_of["slow"], hist["slow"].rows.size());
  EXPECT_EQ(row_of["fast"], hist["fast"].rows.size());
  // The faster plate carries 9 times the kinetic energy: the runs were told apart.
  const std::size_t ke = hist["slow"].col("kinetic_energy");
  EXPECT_NEAR(std::stod(hist["fast"].rows[1][ke]) / std::stod(hist["slow"].rows[1][ke]), 9.0, 0.05);
}

TEST_F(PostPlot, DefaultsToTheEnergiesIntoTheRunsFolder) {
  const auto r = test::run_peridot({"post", "plot", "slow", "--csv", "d.csv"}, dir_->path());
  ASSERT_EQ(r.status, 0) << r.err;
  std::uint32_t w = 0, h = 0;
  EXPECT_TRUE(png_size(at("slow/plot.png"), w, h));
  const Table drawn = read_csv(at("d.csv"));
  EXPECT_NE(std::find(drawn.header.begin(), drawn.header.end(), "kinetic_energy"),
            drawn.header.end());
  for (std::size_t c = 2; c < drawn.header.size(); ++c)
    EXPECT_TRUE(drawn.header[c] == "external_work" ||
                drawn.header[c].find("_energy") != std::string::npos)
        << drawn.header[c];
}

TEST_F(PostPlot, AgainstAnotherColumn) {
  const auto r = test::run_peridot(
      {"post", "plot", "fast", "--columns", "kinetic_energy", "--x", "-step", "--csv", "x.csv"},
      dir_->path());
  ASSERT_EQ(r.status, 0) << r.err;
  const Table drawn = read_csv(at("x.csv"));
  EXPECT_EQ(drawn.header[1], "-step");
  ASSERT_EQ(drawn.rows.size(), 21u);
  EXPECT_EQ(std::stod(drawn.rows[20][1]), -20.0);
}

TEST_F(PostPlot, BadInputExitsTwoNamingWhatIsWrong) {
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases{
      {{"post", "plot", "slow", "--columns", "kinetic_enrgy"},
       "slow/history.csv: no column 'kinetic_enrgy'; did you mean kinetic_energy"},
      {{"post", "plot", "slow", "--columns", "*_velocity"}, "no column matches '*_velocity'"},
      {{"post", "plot", "nowhere"}, "nowhere: no such output folder or history file"},
      {{"post", "plot", "slow", "--x", "*_energy"}, "matches"},
      {{"post", "plot", "slow", "--x", "tim"}, "no column 'tim'"},
  };
  for (const auto& c : cases) {
    const auto r = test::run_peridot(c.args, dir_->path());
    EXPECT_EQ(r.status, 2) << c.says << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
  }
  // A folder without a history, and a history with a value that is not a number.
  fs::create_directories(at("empty"));
  auto r = test::run_peridot({"post", "plot", "empty"}, dir_->path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("empty: no history.csv"), std::string::npos) << r.err;
  std::ofstream(at("bad.csv")) << "step,time,kinetic_energy\n0,0,0\n1,1e-8,oops\n";
  r = test::run_peridot({"post", "plot", "bad.csv", "--columns", "kinetic_energy"}, dir_->path());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.csv:3: column 'kinetic_energy': 'oops' is not a number"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace peridot
