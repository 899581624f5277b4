// The deck's shapes (blocks' and node sets' regions), node sets and no-fail regions.
#include <fmt/format.h>

#include <algorithm>
#include <memory>

#include "peridot/config/deck_sections.hpp"

namespace peridot::config::deck {

namespace {

const std::vector<std::string> kShapeKeys3 = {"box",   "cylinder",   "sphere",
                                              "union", "difference", "ogive"};
const std::vector<std::string> kShapeKeys2 = {"rectangle", "disk",  "annulus",   "polygon",
                                              "half_disk", "union", "difference"};
std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
  return out;
}

// A shape is a map with exactly one shape key: {box: {...}}. Plane shapes in 2D, solids in 3D.
geometry::ShapePtr parse_shape_entry(const MapReader& r, const std::string& key, int dim) {
  const YAML::Node v = r.node()[key];
  YAML::Node out(YAML::NodeType::Map);
  r.record(key, out);
  const std::string path = r.key_path(key);
  const std::string* file = r.file();
  if (key == "box") {
    MapReader b(v, path, file, r.out()[key], {"min", "max"});
    const Vec3 lo = b.vec3("min"), hi = b.vec3("max");
    for (int d = 0; d < 3; ++d)
      if (!(hi[d] > lo[d]))
        b.fail("max", fmt::format("box max must exceed min in every component ({} <= {} in "
                                  "component {})",
                                  hi[d], lo[d], d));
    return std::make_shared<geometry::Box>(lo, hi);
  }
  if (key == "cylinder") {
    MapReader c(v, path, file, r.out()[key], {"base", "axis", "radius", "inner_radius", "length"});
    const Vec3 base = c.vec3("base"), axis = c.vec3("axis");
    if (norm(axis) == 0) c.fail("axis", "axis must not be the zero vector");
    const double radius = c.positive("radius");
    const double inner = c.number("inner_radius", 0.0);
    if (inner < 0 || inner >= radius)
      c.fail("inner_radius",
             fmt::format("expected 0 <= inner_radius < radius ({}), got {}", radius, inner));
    const double length = c.positive("length");
    return std::make_shared<geometry::Cylinder>(base, axis, radius, inner, length);
  }
  if (key == "ogive") {
    MapReader c(v, path, file, r.out()[key],
                {"base", "axis", "radius", "length", "caliber_radius_head"});
    const Vec3 base = c.vec3("base"), axis = c.vec3("axis");
    if (norm(axis) == 0) c.fail("axis", "axis must not be the zero vector");
    const double radius = c.positive("radius");
    const double length = c.number("length");
    if (!(length >= 0))
      c.fail("length",
             fmt::format("expected a shank length >= 0 (0: the nose alone), got {}", length));
    const double crh = c.number("caliber_radius_head");
    if (!(crh >= 0.5))
      c.fail("caliber_radius_head",
             fmt::format("expected a caliber-radius-head ratio >= 0.5 (0.5: a hemisphere; below "
                         "it no arc is tangent to the shank), got {}",
                         crh));
    return std::make_shared<geometry::Ogive>(base, axis, radius, length, crh);
  }
  if (key == "sphere") {
    MapReader s(v, path, file, r.out()[key], {"center", "radius"});
    return std::make_shared<geometry::Sphere>(s.vec3("center"), s.positive("radius"));
  }
  if (key == "rectangle") {
    MapReader b(v, path, file, r.out()[key], {"min", "max"});
    const Vec3 lo = b.vec3("min", 2), hi = b.vec3("max", 2);
    for (int d = 0; d < 2; ++d)
      if (!(hi[d] > lo[d]))
        b.fail("max", fmt::format("rectangle max must exceed min in x and y ({} <= {} in "
                                  "component {})",
                                  hi[d], lo[d], d));
    return std::make_shared<geometry::Rectangle>(lo.x, lo.y, hi.x, hi.y);
  }
  if (key == "disk" || key == "annulus") {
    const bool ring = key == "annulus";
    MapReader c(v, path, file, r.out()[key],
                ring ? std::vector<std::string>{"center", "radius", "inner_radius"}
                     : std::vector<std::string>{"center", "radius"});
    const Vec3 centre = c.vec3("center", 2);
    const double radius = c.positive("radius");
    const double inner = ring ? c.positive("inner_radius") : 0.0;
    if (inner >= radius)
      c.fail("inner_radius",
             fmt::format("expected inner_radius < radius ({}), got {}", radius, inner));
    return std::make_shared<geometry::Disk>(centre.x, centre.y, radius, inner);
  }
  if (key == "half_disk") {
    MapReader c(v, path, file, r.out()[key], {"center", "radius", "normal"});
    const Vec3 centre = c.vec3("center", 2), normal = c.vec3("normal", 2);
    if (normal.x == 0 && normal.y == 0) c.fail("normal", "normal must not be the zero vector");
    return std::make_shared<geometry::HalfDisk>(centre.x, centre.y, c.positive("radius"), normal.x,
                                                normal.y);
  }
  if (key == "polygon") {
    MapReader c(v, path, file, r.out()[key], {"points"});
    const YAML::Node pts = c.node()["points"];
    if (!pts.IsSequence() || pts.size() < 3)
      c.fail("points", "expected a list of at least 3 points [[x, y], ...]");
    std::vector<std::pair<double, double>> vertices;
    YAML::Node rec(YAML::NodeType::Sequence);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      double x = 0, y = 0;
      if (!pts[i].IsSequence() || pts[i].size() != 2 ||
          !YAML::convert<double>::decode(pts[i][0], x) ||
          !YAML::convert<double>::decode(pts[i][1], y) || !std::isfinite(x) || !std::isfinite(y))
        throw InputError(location_of(pts[i], file, c.key_path("points")),
                         fmt::format("point {} of the polygon: expected [x, y]", i));
      vertices.emplace_back(x, y);
      YAML::Node p(YAML::NodeType::Sequence);
      p.SetStyle(YAML::EmitterStyle::Flow);
      p.push_back(x);
      p.push_back(y);
      rec.push_back(p);
    }
    c.record("points", rec);
    auto poly = std::make_shared<geometry::Polygon>(std::move(vertices));
    if (!(poly->volume() > 0)) c.fail("points", "the polygon has no area");
    return poly;
  }
  // union / difference: a list of shapes
  if (!v.IsSequence() || v.size() == 0)
    throw InputError(location_of(v, file, path), "expected a list of shapes");
  if (key == "difference" && v.size() != 2)
    throw InputError(
        location_of(v, file, path),
        fmt::format("difference takes exactly two shapes [A, B] (A minus B), got {}", v.size()));
  YAML::Node seq(YAML::NodeType::Sequence);
  std::vector<geometry::ShapePtr> parts;
  for (std::size_t i = 0; i < v.size(); ++i) {
    YAML::Node o(YAML::NodeType::Map);
    parts.push_back(parse_shape_node(v[i], fmt::format("{}[{}]", path, i), file, o, dim));
    seq.push_back(o);
  }
  r.record(key, seq);
  if (key == "difference") return std::make_shared<geometry::Difference>(parts[0], parts[1]);
  return std::make_shared<geometry::Union>(std::move(parts));
}

}  // namespace

const std::vector<std::string>& shape_keys(int dim) {
  return dim == 2 ? kShapeKeys2 : kShapeKeys3;
}

// Names a solid used in 2D or a plane shape used in 3D, with what to use instead.
void check_shape_dimension(const YAML::Node& node, const std::string& path, const std::string* file,
                           int dim) {
  if (!node.IsMap()) return;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string k = it->first.Scalar();
    const auto& other = shape_keys(dim == 2 ? 3 : 2);
    const auto& mine = shape_keys(dim);
    if (std::find(other.begin(), other.end(), k) != other.end() &&
        std::find(mine.begin(), mine.end(), k) == mine.end())
      throw InputError(location_of(it->first, file, path + "." + k),
                       fmt::format("'{}' is a {} shape but the model is {}D (discretization."
                                   "dimension); use one of: {}",
                                   k, dim == 2 ? "3D" : "2D", dim, joined(mine)));
  }
}

geometry::ShapePtr parse_shape_node(const YAML::Node& node, const std::string& path,
                                    const std::string* file, YAML::Node out, int dim) {
  check_shape_dimension(node, path, file, dim);
  MapReader r(node, path, file, out, shape_keys(dim));
  if (node.size() != 1)
    throw InputError(r.loc(), "a shape is a map with exactly one of: " + joined(shape_keys(dim)));
  return parse_shape_entry(r, node.begin()->first.Scalar(), dim);
}

// The optional single shape key of a map that also has other keys (node sets).
geometry::ShapePtr optional_shape(const MapReader& r, int dim) {
  std::string found;
  for (const auto& k : shape_keys(dim))
    if (r.has(k)) {
      if (!found.empty())
        r.fail(k, fmt::format("only one shape may be given here ('{}' and '{}')", found, k));
      found = k;
    }
  if (found.empty()) return nullptr;
  return parse_shape_entry(r, found, dim);
}

void read_node_sets(const MapReader& top, Config& c) {
  const std::string* file = top.file();
  if (!top.has("node_sets")) return;
  const YAML::Node& sets = top.node()["node_sets"];
  if (!sets.IsMap()) top.fail("node_sets", "expected a map of named node sets");
  YAML::Node sout(YAML::NodeType::Map);
  top.record("node_sets", sout);
  for (auto it = sets.begin(); it != sets.end(); ++it) {
    NodeSet ns;
    ns.name = it->first.Scalar();
    YAML::Node o(YAML::NodeType::Map);
    top.out()["node_sets"][ns.name] = o;
    std::vector<std::string> allowed = {"block", "blocks", "mesh_set"};
    const auto& keys = shape_keys(c.discretization.dimension);
    allowed.insert(allowed.end(), keys.begin(), keys.end());
    check_shape_dimension(it->second, "node_sets." + ns.name, file, c.discretization.dimension);
    MapReader r(it->second, "node_sets." + ns.name, file, top.out()["node_sets"][ns.name], allowed);
    ns.loc = r.loc();
    if (r.has("block") && r.has("blocks")) r.fail("blocks", "give 'block' or 'blocks', not both");
    if (r.has("block")) ns.blocks.push_back(r.string("block"));
    if (r.has("blocks")) {
      const YAML::Node& b = r.node()["blocks"];
      if (!b.IsSequence()) r.fail("blocks", "expected a list of block names");
      for (const auto& x : b) ns.blocks.push_back(x.Scalar());
      r.record("blocks", b);
    }
    const auto names = names_of(c.blocks);
    for (const auto& b : ns.blocks)
      if (std::find(names.begin(), names.end(), b) == names.end())
        r.fail(r.has("block") ? "block" : "blocks",
               fmt::format("no block named '{}'{}", b, did_you_mean(b, names)));
    ns.region = optional_shape(r, c.discretization.dimension);
    if (r.has("mesh_set")) {
      // A set of the blocks' meshes (geometry/mesh.hpp): looked up when the meshes are read.
      ns.mesh_set = r.string("mesh_set");
      ns.mesh_set_loc = r.loc("mesh_set");
      if (ns.mesh_set.empty()) r.fail("mesh_set", "the set's name is empty");
      const bool any = std::any_of(c.blocks.begin(), c.blocks.end(), [&](const Block& b) {
        return b.mesh && (ns.blocks.empty() ||
                          std::find(ns.blocks.begin(), ns.blocks.end(), b.name) != ns.blocks.end());
      });
      if (!any)
        r.fail("mesh_set", ns.blocks.empty() ? "no block reads a mesh (nodes: {mesh: ...})"
                                             : "none of the node set's blocks reads a mesh "
                                               "(nodes: {mesh: ...})");
    }
    c.node_sets.push_back(std::move(ns));
  }
}

void read_no_fail(const MapReader& top, Config& c) {
  const std::string* file = top.file();
  if (!top.has("no_fail")) return;
  const YAML::Node& v = top.node()["no_fail"];
  if (!v.IsSequence() || v.size() == 0)
    top.fail("no_fail", "expected a list of node set names, e.g. [grips, load_point]");
  const auto names = names_of(c.node_sets);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string name = v[i].IsScalar() ? v[i].Scalar() : std::string();
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw InputError(
          location_of(v[i], file, fmt::format("no_fail[{}]", i)),
          name.empty() ? std::string("expected a node set name")
                       : fmt::format("no node set named '{}'{}", name, did_you_mean(name, names)));
    c.no_fail.push_back(name);
  }
  top.record("no_fail", v);
}

}  // namespace peridot::config::deck
