// What the `peridot post` subcommands share (post_commands.hpp).
#include "post_commands.hpp"

#include <fmt/format.h>

#include <sstream>

#include "peridot/core/error.hpp"

namespace peridot::cli {

std::vector<double> parse_numbers(const std::string& option, const std::string& text,
                                  const std::string& expected) {
  std::stringstream ss(text);
  std::string item;
  std::vector<double> v;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    try {
      v.push_back(std::stod(item, &used));
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size())
      throw InputError(fmt::format("{} '{}': '{}' is not a number{}", option, text, item,
                                   expected.empty() ? "" : " (" + expected + ")"));
  }
  return v;
}

}  // namespace peridot::cli
