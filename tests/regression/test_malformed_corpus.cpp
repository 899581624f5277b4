// The malformed-input corpus (tests/corpus/malformed, see its README.md): every deck there is
// run through the real binary and must be refused with exit status 2 and one message
// "FILE:LINE:COL: error: 'KEY': ..." naming the expected file, line and key (or, for the
// entries marked as warnings, accepted by `peridot check` with such a warning line). No entry
// may crash, hang or run: each is killed after a time limit, and outside the sanitizer builds
// it runs under an address-space limit, so that a missing estimate shows as a failure rather
// than as a machine out of memory.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "binary.hpp"

namespace {

namespace fs = std::filesystem;
using peridot::test::regex_escape;
using peridot::test::Result;
using peridot::test::run_peridot;
using peridot::test::RunLimits;

const fs::path kCorpus = fs::path(PERIDOT_SOURCE_DIR) / "tests" / "corpus" / "malformed";

// What an entry expects, from its header comments (README.md).
struct Entry {
  fs::path deck;
  std::string expect;  // "error" or "warning"
  int line = 0;
  std::string key;  // "-": no key in the message
  fs::path file;    // the file the message names (default: the deck)
  std::vector<std::string> says;
  std::vector<std::string> commands;  // "check", "run"
  std::string problem;                // a directive that does not parse
  bool needs_gmsh = false;            // '# requires: gmsh': a .msh mesh (skipped without Gmsh)
  bool needs_exodus = false;          // '# requires: exodus': skipped without Exodus II
};

Entry read_entry(const fs::path& deck) {
  Entry e;
  e.deck = deck;
  e.file = deck;
  std::ifstream in(deck);
  std::string text, command;
  for (std::string line; std::getline(in, line);) {
    auto value = [&](const std::string& name) -> std::optional<std::string> {
      const std::string tag = "# " + name + ":";
      if (line.rfind(tag, 0) != 0) return std::nullopt;
      std::string v = line.substr(tag.size());
      v.erase(0, v.find_first_not_of(' '));
      v.erase(v.find_last_not_of(" \r") + 1);
      return v;
    };
    if (auto v = value("expect")) e.expect = *v;
    if (auto v = value("where")) {
      std::istringstream ss(*v);
      if (!(ss >> e.line >> e.key)) e.problem = "'# where: LINE KEY' does not parse: " + *v;
    }
    if (auto v = value("file")) e.file = kCorpus / *v;
    if (auto v = value("says")) e.says.push_back(*v);
    if (auto v = value("command")) command = *v;
    if (auto v = value("requires")) {
      if (*v == "gmsh")
        e.needs_gmsh = true;
      else if (*v == "exodus")
        e.needs_exodus = true;
      else
        e.problem = "'# requires:' takes only 'gmsh' or 'exodus', got '" + *v + "'";
    }
  }
  if (e.expect != "error" && e.expect != "warning")
    e.problem = "'# expect:' must be 'error' or 'warning', got '" + e.expect + "'";
  if (e.line <= 0 && e.problem.empty()) e.problem = "no '# where: LINE KEY'";
  if (command.empty()) command = e.expect == "error" ? "both" : "check";
  if (command == "both")
    e.commands = {"check", "run"};
  else if (command == "check" || command == "run")
    e.commands = {command};
  else
    e.problem = "'# command:' must be check, run or both, got '" + command + "'";
  return e;
}

std::vector<std::string> entry_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& f : fs::directory_iterator(kCorpus, ec))
    if (f.path().extension() == ".yaml") names.push_back(f.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

class MalformedInput : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("peridot-corpus-" + std::to_string(getpid()) + "-" + test_name({GetParam(), 0}));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

// AddressSanitizer reserves terabytes of address space for its shadow memory: no limit there.
// GCC says it is on with __SANITIZE_ADDRESS__, clang with __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define PERIDOT_TESTS_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PERIDOT_TESTS_ASAN 1
#endif
#endif

RunLimits limits() {
  RunLimits l;
  l.seconds = 60;
#if !defined(PERIDOT_TESTS_ASAN)
  l.address_space = std::size_t{8} << 30;  // a refusal must come before any large allocation
#endif
  l.env = {"OMP_NUM_THREADS=2"};
  return l;
}

TEST_P(MalformedInput, IsRefusedWithFileLineAndKey) {
  const Entry e = read_entry(kCorpus / (GetParam() + ".yaml"));
  ASSERT_TRUE(e.problem.empty()) << e.deck << ": " << e.problem;
#ifndef PERIDOT_HAVE_GMSH
  if (e.needs_gmsh) GTEST_SKIP() << "a .msh mesh: this build has no Gmsh";
#endif
#ifndef PERIDOT_HAVE_EXODUS
  if (e.needs_exodus) GTEST_SKIP() << "an Exodus file: this build has no Exodus II";
#endif
  const std::string key = e.key == "-" ? "" : "'" + regex_escape(e.key) + "': ";
  const std::string where = regex_escape(e.file.string()) + ":" + std::to_string(e.line) +
                            ":[0-9]+: " + e.expect + ": " + key;
  for (const auto& command : e.commands) {
    SCOPED_TRACE("peridot " + command + " " + e.deck.string());
    const fs::path out = dir_ / "out";
    const Result r =
        command == "run"
            ? run_peridot({"run", e.deck.string(), "-q", "-o", out.string()}, dir_, limits())
            : run_peridot({"check", e.deck.string()}, dir_, limits());
    ASSERT_FALSE(r.timed_out) << "still running after the time limit";
    EXPECT_FALSE(r.signaled) << "killed by signal " << r.status - 128 << "; stderr:\n" << r.err;
    for (const char* crash : {"terminate called", "what()", "Aborted", "core dumped",
                              "Segmentation", "bad_alloc", "Sanitizer", "runtime error"})
      EXPECT_EQ((r.out + r.err).find(crash), std::string::npos) << "stderr:\n" << r.err;
    const std::string shown = e.expect == "error" ? r.err : r.out + r.err;
    if (e.expect == "error") {
      EXPECT_EQ(r.status, 2) << "stderr:\n" << r.err;
      EXPECT_EQ(r.err.find("peridot: error:"), std::string::npos) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1)
          << "expected one line on stderr, got:\n"
          << r.err;
      EXPECT_TRUE(std::regex_search(r.err, std::regex("^" + where)))
          << "stderr does not start with /" << where << "/:\n"
          << r.err;
      // Refused before anything is computed: no output folder (entries that fail during the run
      // are marked 'command: run').
      if (e.commands.size() == 2) {
        EXPECT_FALSE(fs::exists(out)) << "the run created its output folder";
      }
    } else {
      EXPECT_EQ(r.status, 0) << "stderr:\n" << r.err;
      EXPECT_TRUE(std::regex_search(shown, std::regex("(^|\n)" + where)))
          << "no line /" << where << "/ in:\n"
          << shown;
    }
    for (const auto& s : e.says)
      EXPECT_NE(shown.find(s), std::string::npos) << "the output lacks '" << s << "':\n" << shown;
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, MalformedInput, ::testing::ValuesIn(entry_names()), test_name);

// The corpus exists, its entries are where the suite looks for them, and it holds at least the
// 100 entries issue 19 asks for (208 when this was written).
TEST(MalformedCorpus, HoldsAtLeastAHundredEntries) {
  EXPECT_GE(entry_names().size(), 100u) << kCorpus;
}

}  // namespace
