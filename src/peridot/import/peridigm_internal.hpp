#pragma once
// What the two halves of the Peridigm mapping share: the reading helpers (typed values, paths
// in errors, the check that every parameter of a list was read) and the deck being built.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "peridot/core/vec3.hpp"
#include "peridot/import/param_tree.hpp"

namespace peridot::peridigm {

struct Ctx {
  std::string file;  // the Peridigm deck, as given
  std::filesystem::path deck_dir, out_dir;
  std::vector<std::string> notes;

  [[noreturn]] void fail(const Param& p, const std::string& message) const;
  const Param& require(const Param& list, const std::string& name) const;
  double number(const Param& p) const;
  int integer(const Param& p) const;
  bool boolean(const Param& p) const;
  const std::string& text(const Param& p) const;
  const Param& list(const Param& p) const;  // p, which must be a parameter list
  // Fails at the first parameter of the list that the mapping did not read.
  void all_read(const Param& list) const;
  // A path of the deck (relative to the Peridigm deck's folder) as the Peridot deck names it.
  std::string path_for_output(const std::string& relative) const;
};

// Peridigm's names are compared as its tidy_string does: upper case, trimmed, blanks as '_'.
std::string tidy(const std::string& name);
// A Peridot name for a Peridigm one: lower case, non-alphanumerics as '_'.
std::string slug(const std::string& name);
// A Peridigm expression (RTC syntax) as a Peridot one (muParser), or an error at p.
std::string expression(const Ctx& ctx, const Param& p);
// A number written back without loss: the deck's own text when it is a plain number.
YAML::Node num(double v);

// The nodes of a text-file discretization, in file order (Peridigm's global ids, 1-based).
struct TextNodes {
  std::vector<Vec3> x;
  std::vector<int> block;
  double min_volume = 0;
};

struct Built {
  std::string discretization_type;       // "Exodus", "Text File", "PdQuickGrid"
  TextNodes nodes;                       // Text File only
  double min_spacing = 0;                // the smallest spacing of the blocks
  std::vector<std::string> block_names;  // Peridot block names (block_N)
  YAML::Node discretization{YAML::NodeType::Map};
  YAML::Node blocks{YAML::NodeType::Sequence};
  YAML::Node materials{YAML::NodeType::Map};
  YAML::Node precracks{YAML::NodeType::Sequence};
  YAML::Node interfaces{YAML::NodeType::Sequence};
  YAML::Node node_sets{YAML::NodeType::Map};
  YAML::Node initial{YAML::NodeType::Sequence};
  YAML::Node boundary{YAML::NodeType::Sequence};
  YAML::Node contact{YAML::NodeType::Map};
  YAML::Node solver{YAML::NodeType::Map};
  YAML::Node output{YAML::NodeType::Map};
};

// peridigm_conditions.cpp: the sections after the model (they need its nodes and blocks).
void map_boundary_conditions(Ctx& ctx, const Param& bcs, Built& b);
void map_solver(Ctx& ctx, const Param& solver, Built& b);
void map_contact(Ctx& ctx, const Param& contact, Built& b);
void map_output(Ctx& ctx, const Param& output, Built& b);

}  // namespace peridot::peridigm
