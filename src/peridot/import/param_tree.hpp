#pragma once
// A Peridigm input deck as a tree of named parameters, read from either of its two forms:
// Peridigm's YAML (param_yaml.cpp, yaml-cpp) or Trilinos' Teuchos ParameterList XML
// (param_xml.cpp, expat). A node is a list (children) or a value (text, with the type the XML
// gave or "" for YAML). Each keeps its line in the deck, and the mapping (peridigm.cpp) marks
// the parameters it reads, so that one it never read is reported instead of dropped.
#include <string>
#include <vector>

#include "peridot/core/error.hpp"

namespace peridot::peridigm {

struct Param {
  std::string name;
  bool is_list = false;
  std::string type;   // XML: "double", "int", "string", "bool"; YAML: ""
  std::string value;  // a value's text
  int line = 0;
  std::string path;  // "Peridigm.Materials.My Material.Density"
  std::vector<Param> children;
  mutable bool used = false;

  // The child of this name, or nullptr; marks it read.
  const Param* find(const std::string& child) const;
};

// The deck's root (the list under "Peridigm", or the XML's outer ParameterList). Throws
// InputError naming the file and line on a deck that does not parse.
Param read_param_yaml(const std::string& text, const std::string& file);
Param read_param_xml(const std::string& text, const std::string& file);

}  // namespace peridot::peridigm
