// A Peridigm deck in YAML, read with yaml-cpp: a map "Peridigm:" of maps and scalars, as
// Peridigm's own YAML reader takes it. Every error names the file and line.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "peridot/import/param_tree.hpp"

namespace peridot::peridigm {

const Param* Param::find(const std::string& child) const {
  for (const Param& c : children)
    if (c.name == child) {
      c.used = true;
      return &c;
    }
  return nullptr;
}

namespace {

int line_of(const YAML::Node& n) {
  return n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
}

Param convert(const YAML::Node& node, const std::string& name, const std::string& path, int line,
              const std::string& file) {
  Param p;
  p.name = name;
  p.path = path;
  p.line = line;
  if (node.IsScalar()) {
    p.value = node.Scalar();
    return p;
  }
  if (node.IsNull()) {
    p.value = "";
    return p;
  }
  if (!node.IsMap())
    throw InputError(SourceLoc{file, line, 0, path},
                     "expected a parameter list (a map) or a value: Peridigm decks have no "
                     "YAML sequences");
  p.is_list = true;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar())
      throw InputError(SourceLoc{file, line_of(kv.first), 0, path}, "a key must be a name");
    const std::string key = kv.first.Scalar();
    for (const Param& c : p.children)
      if (c.name == key)
        throw InputError(SourceLoc{file, line_of(kv.first), 0, path + "." + key},
                         fmt::format("given twice (first at line {})", c.line));
    p.children.push_back(convert(kv.second, key, path + "." + key, line_of(kv.first), file));
  }
  return p;
}

}  // namespace

Param read_param_yaml(const std::string& text, const std::string& file) {
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(SourceLoc{file, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                               e.mark.column >= 0 ? e.mark.column + 1 : 0, ""},
                     "malformed YAML: " + e.msg);
  }
  if (!doc.IsMap() || !doc["Peridigm"])
    throw InputError(SourceLoc{file, 1, 0, ""},
                     "a Peridigm YAML deck is a map with the one key 'Peridigm'");
  if (doc.size() != 1)
    for (const auto& kv : doc)
      if (kv.first.Scalar() != "Peridigm")
        throw InputError(SourceLoc{file, line_of(kv.first), 0, kv.first.Scalar()},
                         "unknown top-level key: the deck's parameters go under 'Peridigm'");
  const YAML::Node root = doc["Peridigm"];
  Param p = convert(root, "Peridigm", "Peridigm", line_of(root), file);
  if (!p.is_list)
    throw InputError(SourceLoc{file, line_of(root), 0, "Peridigm"},
                     "expected the deck's parameter lists under 'Peridigm'");
  return p;
}

}  // namespace peridot::peridigm
