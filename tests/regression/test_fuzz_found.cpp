// The inputs fuzzing found (tests/fuzz/<harness>/found): each crashed, hung or allocated without
// bound before its fix. Each is fed through the same entry point as the harness that found it
// (tests/fuzz/entry.hpp), where it must now end as a peridot input error or be read. Under the
// sanitizers a crash or an overflow fails the test; a hang runs into ctest's time limit.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "../fuzz/entry.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kFuzz = fs::path(PERIDOT_SOURCE_DIR) / "tests" / "fuzz";

std::vector<fs::path> found(const std::string& harness) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kFuzz / harness / "found"))
    if (e.is_regular_file()) out.push_back(e.path());
  return out;
}

void replay(const std::string& harness, const std::function<void(std::string_view)>& entry,
            std::size_t at_least) {
  const std::vector<fs::path> inputs = found(harness);
  EXPECT_GE(inputs.size(), at_least);
  for (const fs::path& p : inputs) {
    SCOPED_TRACE(p.string());
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_NO_THROW(entry(ss.str()));
  }
}

}  // namespace

// A material without `model` (yaml-cpp's InvalidNode escaped); a deck starting with ','
// (yaml-cpp's LoadAll looped forever, allocating).
TEST(FuzzFound, Decks) {
  replay("deck", peridot::fuzz::deck, 2);
}

// NumberOfPoints far beyond the file (1e11: the arrays were allocated before the file was
// checked to hold them; 7.7e17: the block's size overflowed).
TEST(FuzzFound, Frames) {
  replay("frames", peridot::fuzz::frames, 2);
}
