#pragma once
// The deck's section readers (config/deck_*.cpp), called in order by parse_deck (deck.cpp), and
// the helpers they share. Internal to config/: each reader reads its top-level keys from `top`,
// records what it read (given or defaulted) in the resolved deck, fills its part of the Config
// and throws InputError naming the file, line and dotted key. A reader may use what the
// readers before it filled in (blocks name materials, loads name blocks and node sets).
#include <yaml-cpp/yaml.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "peridot/config/config.hpp"
#include "peridot/config/reader.hpp"
#include "peridot/geometry/shape.hpp"

namespace peridot::config::deck {

// The entries' names (blocks, materials, node sets), for lookups and "did you mean".
template <class T>
std::vector<std::string> names_of(const std::vector<T>& v) {
  std::vector<std::string> n;
  for (const auto& x : v) n.push_back(x.name);
  return n;
}

// top[key] as a list: an empty one when absent, an error when not a list (deck.cpp).
YAML::Node sequence_at(const MapReader& top, const std::string& key);

// Shapes (deck_shapes.cpp). The shape keys of a dimension (plane shapes in 2D, solids in 3D).
const std::vector<std::string>& shape_keys(int dim);
// A map with exactly one shape key at `path`, recorded in out.
geometry::ShapePtr parse_shape_node(const YAML::Node& node, const std::string& path,
                                    const std::string* file, YAML::Node out, int dim);
// Names a solid used in 2D or a plane shape used in 3D, with what to use instead.
void check_shape_dimension(const YAML::Node& node, const std::string& path, const std::string* file,
                           int dim);
// The optional single shape key of a map that also has other keys (node sets); null if none.
geometry::ShapePtr optional_shape(const MapReader& r, int dim);

// Expressions (deck_loads.cpp). An expression of x, y, z and t that parses and assigns nothing.
void check_expression(const MapReader& r, const YAML::Node& at, const std::string& key,
                      const std::string& text);
// Three expressions: a list [ex, ey, ez] (numbers or strings); in 2D [ex, ey] with ez = 0.
std::array<std::string, 3> expression_list(const MapReader& r, const std::string& key, int dim,
                                           std::array<SourceLoc, 3>* where = nullptr);
// Per-component expressions: a map {x: .., y: .., z: ..} (any subset) or a list of 3.
std::array<std::optional<std::string>, 3> component_expressions(const MapReader& r,
                                                                const std::string& key, int dim,
                                                                std::array<SourceLoc, 3>& where);
// A 2D model's nodes stay in the x-y plane: a z component must be 0 (a constant).
void check_plane_z(const MapReader& r, const std::string& key, int dim);
// A condition's node set or block exists.
void check_target(const Config& c, const Target& t, const SourceLoc& loc);

// The section readers, in the order parse_deck calls them.
void read_discretization(const MapReader& top, Config& c);         // deck_discretization.cpp
void read_materials(const MapReader& top, Config& c);              // material_reader.cpp
void read_blocks(const MapReader& top, Config& c);                 // deck_blocks.cpp
void read_precracks(const MapReader& top, Config& c);              // deck_blocks.cpp
void read_node_sets(const MapReader& top, Config& c);              // deck_shapes.cpp
void read_no_fail(const MapReader& top, Config& c);                // deck_shapes.cpp
void read_interfaces(const MapReader& top, Config& c);             // deck_blocks.cpp
void read_initial_conditions(const MapReader& top, Config& c);     // deck_loads.cpp
void read_boundary_conditions(const MapReader& top, Config& c);    // deck_loads.cpp
void read_solver(const MapReader& top, Config& c);                 // deck_solver.cpp
void parse_contact_and_surfaces(const MapReader& top, Config& c);  // deck_contact.cpp
void check_rigid_conditions(const Config& c);                      // deck_loads.cpp
void read_output(const MapReader& top, Config& c);                 // deck_output.cpp

}  // namespace peridot::config::deck
