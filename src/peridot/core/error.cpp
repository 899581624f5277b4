#include "peridot/core/error.hpp"

#include <fmt/format.h>

namespace peridot {

std::string format_location(const SourceLoc& loc) {
  std::string out = loc.file.empty() ? std::string("<input>") : loc.file;
  if (loc.line > 0) out += fmt::format(":{}", loc.line);
  if (loc.line > 0 && loc.column > 0) out += fmt::format(":{}", loc.column);
  return out;
}

static std::string compose(const SourceLoc& loc, const std::string& message,
                           const char* kind = "error") {
  std::string out = format_location(loc) + ": " + kind + ": ";
  if (!loc.key.empty()) out += "'" + loc.key + "': ";
  return out + message;
}

InputError::InputError(const SourceLoc& loc, const std::string& message)
    : std::runtime_error(compose(loc, message)) {}

std::string format_warning(const SourceLoc& loc, const std::string& message) {
  return compose(loc, message, "warning");
}

}  // namespace peridot
