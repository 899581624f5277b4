#include "peridot/config/exodus_keys.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "peridot/geometry/exodus_mesh.hpp"

namespace peridot::config {

void read_output_format(const MapReader& r, Output& o) {
  if (!r.has("format")) return;
  const YAML::Node v = r.value("format");
  std::vector<YAML::Node> items;
  if (v.IsScalar()) {
    items.push_back(v);
  } else if (v.IsSequence() && v.size() > 0) {
    for (const auto& x : v) items.push_back(x);
  } else {
    r.fail("format", "expected a list of output formats: vtu, exodus (e.g. [vtu, exodus])");
  }
  o.vtu = o.exodus = false;
  for (const auto& x : items) {
    const std::string name = x.IsScalar() ? x.Scalar() : std::string();
    bool& on = name == "vtu" ? o.vtu : o.exodus;
    if (name != "vtu" && name != "exodus")
      r.fail("format", fmt::format("expected vtu or exodus, got '{}'{}", name,
                                   did_you_mean(name, {"vtu", "exodus"})));
    if (on) r.fail("format", fmt::format("'{}' is listed twice", name));
    on = true;
  }
  if (o.exodus && !geometry::have_exodus())
    r.fail("format",
           "this Peridot was built without Exodus II (Debian: libexodusii-dev), so it cannot "
           "write Exodus output; rebuild with it, or use format: [vtu]");
}

YAML::Node output_format_record(const Output& o) {
  YAML::Node list(YAML::NodeType::Sequence);
  if (o.vtu) list.push_back("vtu");
  if (o.exodus) list.push_back("exodus");
  list.SetStyle(YAML::EmitterStyle::Flow);
  return list;
}

bool names_exodus_nodes(const MapReader& b) {
  const YAML::Node& nodes = b.node()["nodes"];
  return nodes && nodes.IsMap() && nodes["exodus"];
}

void read_exodus_nodes(const MapReader& b, Block& blk, const std::filesystem::path& base_dir,
                       int dimension) {
  const MapReader n = b.map(
      "nodes", {"exodus", "block_id"}, [](const std::string& key) -> std::optional<std::string> {
        if (key == "file" || key == "mesh" || key == "group")
          return fmt::format(
              "'{}' does not go with 'exodus': give one of 'file' (a node file), "
              "'mesh' (a .msh or .inp mesh) or 'exodus' (an Exodus II mesh, its "
              "element block chosen by 'block_id')",
              key);
        return std::nullopt;
      });
  if (!geometry::have_exodus())
    n.fail("exodus",
           "this Peridot was built without Exodus II (Debian: libexodusii-dev), so it cannot read "
           "Exodus meshes; rebuild with it, or give the mesh as a Gmsh .msh or Abaqus .inp");
  if (dimension == 2)
    n.fail("exodus", "a mesh's solid elements make nodes of a 3D model; this deck is 2D");
  const std::filesystem::path p(n.string("exodus"));
  blk.node_file = (p.is_absolute() ? p : base_dir / p).string();
  if (!std::filesystem::exists(*blk.node_file))
    n.fail("exodus", fmt::format("Exodus mesh '{}' does not exist", *blk.node_file));
  if (std::filesystem::is_directory(*blk.node_file))
    n.fail("exodus", fmt::format("'{}' is a folder, not an Exodus mesh", *blk.node_file));
  blk.mesh = true;
  blk.exodus = true;
  blk.mesh_loc = n.loc("exodus");
  blk.exodus_block_id = n.integer("block_id", -1, 0);
  blk.mesh_group_loc = n.has("block_id") ? n.loc("block_id") : blk.mesh_loc;
}

}  // namespace peridot::config
