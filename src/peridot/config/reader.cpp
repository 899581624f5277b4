#include "peridot/config/reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace peridot::config {

namespace {
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return fmt::format("'{}'", n.Scalar());
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}
}  // namespace

std::string closest_match(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string m = closest_match(word, candidates);
  return m.empty() ? std::string() : fmt::format(" (did you mean '{}'?)", m);
}

SourceLoc location_of(const YAML::Node& node, const std::string* file, std::string key) {
  SourceLoc loc;
  if (file) loc.file = *file;
  loc.key = std::move(key);
  if (node.IsDefined()) {
    const YAML::Mark m = node.Mark();
    if (m.line >= 0) {
      loc.line = m.line + 1;
      loc.column = m.column + 1;
    }
  }
  return loc;
}

MapReader::MapReader(const YAML::Node& node, std::string path, const std::string* file,
                     YAML::Node out, std::vector<std::string> allowed, const Explain& explain)
    : node_(node), path_(std::move(path)), file_(file), out_(out) {
  if (!node_.IsMap())
    throw InputError(location_of(node_, file_, path_),
                     fmt::format("expected a map of keys, got {}", describe(node_)));
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      if (explain)
        if (auto why = explain(key))
          throw InputError(location_of(it->first, file_, key_path(key)), *why);
      std::string known;
      for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
      throw InputError(
          location_of(it->first, file_, key_path(key)),
          fmt::format("unknown key{}; expected one of: {}", did_you_mean(key, allowed), known));
    }
  }
}

bool MapReader::has(const std::string& key) const {
  const YAML::Node v = node_[key];
  return v.IsDefined() && !v.IsNull();
}
SourceLoc MapReader::loc() const {
  return location_of(node_, file_, path_);
}
SourceLoc MapReader::loc(const std::string& key) const {
  const YAML::Node v = node_[key];
  return location_of(v.IsDefined() ? v : node_, file_, key_path(key));
}
std::string MapReader::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}
void MapReader::fail(const std::string& key, const std::string& message) const {
  throw InputError(loc(key), message);
}

std::optional<double> MapReader::optional_number(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  const YAML::Node v = node_[key];
  double d = 0;
  if (!v.IsScalar() || !YAML::convert<double>::decode(v, d) || !std::isfinite(d))
    fail(key, fmt::format("expected a number, got {}", describe(v)));
  record(key, YAML::Node(d));
  return d;
}
double MapReader::number(const std::string& key) const {
  if (!has(key)) fail(key, "required key is missing (expected a number)");
  return *optional_number(key);
}
double MapReader::number(const std::string& key, double fallback) const {
  if (auto d = optional_number(key)) return *d;
  record(key, YAML::Node(fallback));
  return fallback;
}
std::optional<double> MapReader::optional_positive(const std::string& key) const {
  auto d = optional_number(key);
  if (d && !(*d > 0)) fail(key, fmt::format("expected a positive number, got {}", *d));
  return d;
}
double MapReader::positive(const std::string& key) const {
  if (!has(key)) fail(key, "required key is missing (expected a positive number)");
  return *optional_positive(key);
}
double MapReader::positive(const std::string& key, double fallback) const {
  if (auto d = optional_positive(key)) return *d;
  record(key, YAML::Node(fallback));
  return fallback;
}
std::optional<long> MapReader::optional_integer(const std::string& key, long minimum) const {
  if (!has(key)) return std::nullopt;
  const YAML::Node v = node_[key];
  long i = 0;
  if (!v.IsScalar() || !YAML::convert<long>::decode(v, i))
    fail(key, fmt::format("expected an integer, got {}", describe(v)));
  if (i < minimum) fail(key, fmt::format("expected an integer >= {}, got {}", minimum, i));
  record(key, YAML::Node(i));
  return i;
}
long MapReader::integer(const std::string& key, long fallback, long minimum) const {
  if (auto i = optional_integer(key, minimum)) return *i;
  record(key, YAML::Node(fallback));
  return fallback;
}
std::string MapReader::string(const std::string& key) const {
  if (!has(key)) fail(key, "required key is missing (expected a string)");
  const YAML::Node v = node_[key];
  if (!v.IsScalar()) fail(key, fmt::format("expected a string, got {}", describe(v)));
  record(key, YAML::Node(v.Scalar()));
  return v.Scalar();
}
std::string MapReader::string(const std::string& key, const std::string& fallback) const {
  if (has(key)) return string(key);
  record(key, YAML::Node(fallback));
  return fallback;
}
Vec3 MapReader::vec3(const std::string& key, int dimension) const {
  const std::string want = dimension == 2 ? "a list of 2 (or 3) numbers" : "a list of 3 numbers";
  if (!has(key)) fail(key, "required key is missing (expected " + want + ")");
  const YAML::Node v = node_[key];
  if (!v.IsSequence() || v.size() > 3 ||
      v.size() < static_cast<std::size_t>(dimension == 2 ? 2 : 3))
    fail(key, fmt::format("expected {}, got {}", want,
                          v.IsSequence() ? fmt::format("{} numbers", v.size()) : describe(v)));
  Vec3 out;
  const int n = static_cast<int>(v.size());
  for (int d = 0; d < n; ++d) {
    double x = 0;
    if (!v[d].IsScalar() || !YAML::convert<double>::decode(v[d], x) || !std::isfinite(x))
      throw InputError(location_of(v[d], file_, key_path(key)),
                       fmt::format("expected a number, got {}", describe(v[d])));
    out[d] = x;
  }
  YAML::Node rec(YAML::NodeType::Sequence);
  rec.SetStyle(YAML::EmitterStyle::Flow);
  for (int d = 0; d < n; ++d) rec.push_back(out[d]);
  record(key, rec);
  return out;
}
std::string MapReader::expression_text(const YAML::Node& value, const std::string& key) const {
  if (!value.IsScalar())
    throw InputError(
        location_of(value, file_, key_path(key)),
        fmt::format("expected an expression (a number or a string), got {}", describe(value)));
  return value.Scalar();
}

MapReader MapReader::map(const std::string& key, std::vector<std::string> allowed,
                         const Explain& explain) const {
  if (!has(key)) fail(key, "required key is missing (expected a map)");
  YAML::Node child(YAML::NodeType::Map);
  out_[key] = child;
  return MapReader(node_[key], key_path(key), file_, out_[key], std::move(allowed), explain);
}

}  // namespace peridot::config
