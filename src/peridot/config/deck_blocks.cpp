// The deck's blocks (a shape or a node file or mesh each), pre-cracks and interfaces.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "peridot/geometry/mesh.hpp"

#include "peridot/config/deck_sections.hpp"
#include "peridot/config/exodus_keys.hpp"

namespace peridot::config::deck {

void read_blocks(const MapReader& top, Config& c) {
  const std::string* file = top.file();
  const std::filesystem::path& base_dir = c.base_dir;
  const YAML::Node blocks = sequence_at(top, "blocks");
  if (blocks.size() == 0) top.fail("blocks", "required: a list of at least one block");
  YAML::Node seq(YAML::NodeType::Sequence);
  std::set<std::string> seen;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    YAML::Node o(YAML::NodeType::Map);
    MapReader b(blocks[i], fmt::format("blocks[{}]", i), file, o,
                {"name", "material", "shape", "nodes", "spacing", "horizon", "rigid"});
    Block blk;
    blk.loc = b.loc();
    blk.name = b.string("name");
    blk.loc.key = "blocks." + blk.name;
    if (!seen.insert(blk.name).second)
      b.fail("name", fmt::format("a block named '{}' is already defined", blk.name));
    blk.material = b.string("material");
    const auto mats = names_of(c.materials);
    if (std::find(mats.begin(), mats.end(), blk.material) == mats.end())
      b.fail("material", fmt::format("no material named '{}'{}", blk.material,
                                     did_you_mean(blk.material, mats)));
    if (b.has("shape") == b.has("nodes"))
      throw InputError(b.loc(), "give exactly one of 'shape' or 'nodes' for a block");
    if (b.has("shape")) {
      YAML::Node so(YAML::NodeType::Map);
      o["shape"] = so;
      blk.shape = parse_shape_node(b.node()["shape"], b.key_path("shape"), file, o["shape"],
                                   c.discretization.dimension);
    } else if (names_exodus_nodes(b)) {
      read_exodus_nodes(b, blk, base_dir, c.discretization.dimension);
    } else {
      MapReader n = b.map("nodes", {"file", "block_id", "mesh", "group"});
      // A node file (geometry/lattice.hpp) or a finite-element mesh (geometry/mesh.hpp).
      if (n.has("file") == n.has("mesh"))
        throw InputError(n.loc(),
                         "give one of 'file' (a node file) or 'mesh' (a .msh or .inp "
                         "mesh)");
      blk.mesh = n.has("mesh");
      const std::string key = blk.mesh ? "mesh" : "file";
      if (blk.mesh && n.has("block_id"))
        n.fail("block_id",
               "'block_id' selects a node file's block; a mesh's elements are "
               "chosen by 'group'");
      if (!blk.mesh && n.has("group"))
        n.fail("group",
               "'group' names a mesh's group of elements; a node file's block is "
               "chosen by 'block_id'");
      const std::string rel = n.string(key);
      const std::filesystem::path p(rel);
      blk.node_file = (p.is_absolute() ? p : base_dir / p).string();
      blk.node_file_block = blk.mesh ? -1 : n.integer("block_id", -1, -1);
      const char* what = blk.mesh ? "mesh" : "node file";
      if (!std::filesystem::exists(*blk.node_file))
        n.fail(key, fmt::format("{} '{}' does not exist", what, *blk.node_file));
      if (std::filesystem::is_directory(*blk.node_file))
        n.fail(key, fmt::format("'{}' is a folder, not a {}", *blk.node_file, what));
      if (blk.mesh) {
        if (c.discretization.dimension == 2)
          n.fail("mesh", "a mesh's solid elements make nodes of a 3D model; this deck is 2D");
        if (const std::string why = geometry::mesh_format_problem(*blk.node_file); !why.empty())
          n.fail("mesh", why);
        blk.mesh_loc = n.loc("mesh");
        blk.mesh_group = n.has("group") ? n.string("group") : "";
        blk.mesh_group_loc = n.has("group") ? n.loc("group") : blk.mesh_loc;
        if (n.has("group") && blk.mesh_group.empty()) n.fail("group", "the group's name is empty");
      }
    }
    blk.spacing = b.positive("spacing", c.discretization.spacing);
    const double h = c.discretization.horizon ? *c.discretization.horizon
                                              : c.discretization.horizon_factor * blk.spacing;
    blk.spacing_loc = b.has("spacing") ? b.loc("spacing") : c.discretization.spacing_loc;
    blk.horizon_loc = b.has("horizon") ? b.loc("horizon") : c.discretization.horizon_loc;
    blk.horizon = b.positive("horizon", h);
    if (b.has("rigid") &&
        (!b.value("rigid").IsScalar() || !YAML::convert<bool>::decode(b.value("rigid"), blk.rigid)))
      b.fail("rigid", "expected true or false");
    b.record("rigid", YAML::Node(blk.rigid));
    c.blocks.push_back(std::move(blk));
    seq.push_back(o);
  }
  top.record("blocks", seq);
}

void read_precracks(const MapReader& top, Config& c) {
  const std::string* file = top.file();
  const YAML::Node pcs = sequence_at(top, "precracks");
  YAML::Node seq(YAML::NodeType::Sequence);
  for (std::size_t i = 0; i < pcs.size(); ++i) {
    YAML::Node o(YAML::NodeType::Map);
    const bool plane = c.discretization.dimension == 2;
    MapReader e(pcs[i], fmt::format("precracks[{}]", i), file, o,
                plane ? std::vector<std::string>{"segment", "rectangle"}
                      : std::vector<std::string>{"rectangle"});
    if (e.has("segment") == e.has("rectangle"))
      throw InputError(e.loc(),
                       plane ? "give one of 'segment' or 'rectangle'" : "give a 'rectangle'");
    if (e.has("segment")) {
      // A 2D crack segment is the rectangle through it, normal to the plane, spanning z.
      MapReader r = e.map("segment", {"start", "end"});
      const Vec3 a = r.vec3("start", 2), b = r.vec3("end", 2);
      if (a.x == b.x && a.y == b.y) r.fail("end", "the segment has no length");
      c.precracks.push_back({{a.x, a.y, -1.0}, {b.x - a.x, b.y - a.y, 0.0}, {0, 0, 2.0}, e.loc()});
    } else {
      MapReader r = e.map("rectangle", {"corner", "edge1", "edge2"});
      Precrack p{r.vec3("corner"), r.vec3("edge1"), r.vec3("edge2"), e.loc()};
      if (norm(p.edge1) == 0) r.fail("edge1", "the rectangle's edge is zero: it has no area");
      if (norm(p.edge2) == 0) r.fail("edge2", "the rectangle's edge is zero: it has no area");
      if (norm(cross(p.edge1, p.edge2)) == 0)
        r.fail("edge2", "the rectangle's edges are parallel or zero: it has no area");
      c.precracks.push_back(p);
    }
    seq.push_back(o);
  }
  if (pcs.size()) top.record("precracks", seq);
}

void read_interfaces(const MapReader& top, Config& c) {
  const std::string* file = top.file();
  const YAML::Node ifs = sequence_at(top, "interfaces");
  YAML::Node seq(YAML::NodeType::Sequence);
  const auto names = names_of(c.blocks);
  for (std::size_t i = 0; i < ifs.size(); ++i) {
    YAML::Node o(YAML::NodeType::Map);
    MapReader r(ifs[i], fmt::format("interfaces[{}]", i), file, o,
                {"blocks", "critical_stretch", "fracture_energy", "bonded"});
    Interface in;
    in.loc = r.loc();
    if (!r.has("blocks")) r.fail("blocks", "required: the two blocks, e.g. [plate, insert]");
    const YAML::Node& b = r.node()["blocks"];
    if (!b.IsSequence() || b.size() != 2 || !b[0].IsScalar() || !b[1].IsScalar())
      r.fail("blocks", "expected a list of two block names");
    for (int e = 0; e < 2; ++e) {
      const std::string name = b[e].Scalar();
      if (std::find(names.begin(), names.end(), name) == names.end())
        r.fail("blocks", fmt::format("no block named '{}'{}", name, did_you_mean(name, names)));
      (e == 0 ? in.a : in.b) = name;
    }
    if (in.a == in.b)
      r.fail("blocks",
             "an interface joins two different blocks; a block's own bonds follow "
             "its material's failure law");
    r.record("blocks", b);
    for (const auto& other : c.interfaces)
      if ((other.a == in.a && other.b == in.b) || (other.a == in.b && other.b == in.a))
        r.fail("blocks", fmt::format("blocks {} and {} already have an interface (at line {})",
                                     in.a, in.b, other.loc.line));
    bool bonded = true;
    if (r.has("bonded")) {
      const YAML::Node& v = r.node()["bonded"];
      if (!v.IsScalar() || (v.Scalar() != "true" && v.Scalar() != "false"))
        r.fail("bonded", "expected true or false");
      bonded = v.Scalar() == "true";
      r.record("bonded", YAML::Node(bonded));
    }
    const int given = (r.has("critical_stretch") ? 1 : 0) + (r.has("fracture_energy") ? 1 : 0);
    if (!bonded) {
      if (given)
        r.fail(r.has("critical_stretch") ? "critical_stretch" : "fracture_energy",
               "an unbonded interface has no bonds to fail");
      in.kind = Interface::Kind::Unbonded;
    } else if (given != 1) {
      throw InputError(r.loc(),
                       "give one of critical_stretch or fracture_energy (or "
                       "bonded: false)");
    } else if (r.has("critical_stretch")) {
      in.kind = Interface::Kind::CriticalStretch;
      in.value = r.positive("critical_stretch");
    } else {
      in.kind = Interface::Kind::FractureEnergy;
      in.value = r.positive("fracture_energy");
    }
    c.interfaces.push_back(in);
    seq.push_back(o);
  }
  if (ifs.size()) top.record("interfaces", seq);
}

}  // namespace peridot::config::deck
