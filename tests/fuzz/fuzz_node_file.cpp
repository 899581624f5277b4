// libFuzzer harness: peridot::fuzz::node_file (entry.hpp) on each input.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "entry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  peridot::fuzz::node_file(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
