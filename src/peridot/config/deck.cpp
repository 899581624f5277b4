// The deck: YAML text -> typed Config. Every key is documented in docs/input-reference.md.
#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "peridot/config/config.hpp"
#include "peridot/config/deck_sections.hpp"
#include "peridot/config/yaml_text.hpp"

namespace peridot::config {

namespace deck {

YAML::Node sequence_at(const MapReader& top, const std::string& key) {
  if (!top.has(key)) return YAML::Node(YAML::NodeType::Sequence);
  const YAML::Node v = top.node()[key];
  if (!v.IsSequence())
    throw InputError(top.loc(key), "expected a list (entries starting with '-')");
  return v;
}

}  // namespace deck

const MaterialParams& Config::material(const std::string& name) const {
  for (const auto& m : materials)
    if (m.name == name) return m;
  throw std::out_of_range("no material " + name);
}

Config parse_deck(const std::string& yaml_text, const std::string& file_name,
                  const std::filesystem::path& base_dir) {
  Config c;
  c.file = file_name;
  c.base_dir = base_dir;
  const YAML::Node root = load_yaml_deck(yaml_text, file_name);
  if (!root.IsDefined() || root.IsNull())
    throw InputError(SourceLoc{file_name, 0, 0, ""}, "the deck is empty");
  YAML::Node out(YAML::NodeType::Map);
  const std::string* file = &c.file;
  MapReader top(root, "", file, out,
                {"title", "discretization", "blocks", "materials", "precracks", "node_sets",
                 "no_fail", "interfaces", "initial_conditions", "boundary_conditions", "solver",
                 "output", "contact", "walls", "indenters"});
  if (top.has("title")) top.string("title");
  deck::read_discretization(top, c);
  deck::read_materials(top, c);
  deck::read_blocks(top, c);
  deck::read_precracks(top, c);
  deck::read_node_sets(top, c);
  deck::read_no_fail(top, c);
  deck::read_interfaces(top, c);
  deck::read_initial_conditions(top, c);
  deck::read_boundary_conditions(top, c);
  deck::read_solver(top, c);
  deck::parse_contact_and_surfaces(top, c);
  deck::check_rigid_conditions(c);
  deck::read_output(top, c);

  YAML::Emitter em;
  em << out;
  c.resolved_yaml = em.c_str();
  {
    // What a restart must find unchanged: all but the output, and (explicit) the final time.
    YAML::Node physics = YAML::Clone(out);
    physics.remove("output");
    if (c.solver.type != "quasi_static" && physics["solver"]) {
      physics["solver"].remove("final_time");
      physics["solver"].remove("steps");
    }
    YAML::Emitter pe;
    pe << physics;
    c.physics_yaml = pe.c_str();
  }
  return c;
}

Config load_deck(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(SourceLoc{path, 0, 0, ""}, "is a folder, not a deck file");
  std::ifstream in(path);
  if (!in) {
    if (!std::filesystem::exists(path)) throw InputError(SourceLoc{path, 0, 0, ""}, "no such file");
    throw InputError(SourceLoc{path, 0, 0, ""}, "cannot read the file");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  const std::filesystem::path base = std::filesystem::absolute(path).parent_path();
  return parse_deck(ss.str(), path, base);
}

}  // namespace peridot::config