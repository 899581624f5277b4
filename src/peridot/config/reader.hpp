#pragma once
// Typed access to one YAML map of the deck: unknown keys are errors with a "did you mean",
// wrong types and out-of-range values name the file, line and dotted key. Every value read
// (given or defaulted) is recorded in a parallel "resolved" tree, written to the run log.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "peridot/core/error.hpp"
#include "peridot/core/vec3.hpp"

namespace peridot::config {

// Closest candidate within a small edit distance, or "" when none is close.
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);
// " (did you mean 'x'?)" or "".
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

class MapReader {
 public:
  // For a key not in `allowed`: a message that explains it better than "unknown key" (say, the
  // models that take it), or nullopt for the default message.
  using Explain = std::function<std::optional<std::string>(const std::string& key)>;
  MapReader(const YAML::Node& node, std::string path, const std::string* file, YAML::Node out,
            std::vector<std::string> allowed, const Explain& explain = {});

  bool has(const std::string& key) const;
  SourceLoc loc() const;                        // of the map itself
  SourceLoc loc(const std::string& key) const;  // of the key's value (the map if absent)
  const std::string& path() const { return path_; }
  std::string key_path(const std::string& key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  double number(const std::string& key) const;  // required
  double number(const std::string& key, double fallback) const;
  std::optional<double> optional_number(const std::string& key) const;
  double positive(const std::string& key) const;  // required, > 0
  double positive(const std::string& key, double fallback) const;
  std::optional<double> optional_positive(const std::string& key) const;
  long integer(const std::string& key, long fallback, long minimum) const;
  std::optional<long> optional_integer(const std::string& key, long minimum) const;
  std::string string(const std::string& key) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  // A point or vector: 3 numbers; in 2D (dimension 2) 2 or 3, z defaulting to 0.
  Vec3 vec3(const std::string& key, int dimension = 3) const;
  // An expression given as a number or a string; recorded as a string.
  std::string expression_text(const YAML::Node& value, const std::string& key) const;

  MapReader map(const std::string& key, std::vector<std::string> allowed,
                const Explain& explain = {}) const;
  const YAML::Node& node() const { return node_; }
  YAML::Node value(const std::string& key) const { return node_[key]; }
  YAML::Node out() const { return out_; }
  const std::string* file() const { return file_; }
  void record(const std::string& key, const YAML::Node& value) const { out_[key] = value; }

 private:
  YAML::Node node_;
  std::string path_;
  const std::string* file_;
  mutable YAML::Node out_;
};

SourceLoc location_of(const YAML::Node& node, const std::string* file, std::string key);

}  // namespace peridot::config
