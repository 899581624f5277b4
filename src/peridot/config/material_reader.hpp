#pragma once
// The deck's `materials` entries, read against each model's declaration of its keys
// (material/parameters.hpp): the reader knows no model by its keys.
#include <yaml-cpp/yaml.h>

#include <string>

#include "peridot/material/material.hpp"

namespace peridot::config {

// Reads materials.<name> (node), recording every value read or defaulted in out. Throws
// InputError naming the file, line and dotted key.
MaterialParams read_material(const YAML::Node& node, const std::string& name,
                             const std::string* file, YAML::Node out);

}  // namespace peridot::config
