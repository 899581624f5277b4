// The deck: YAML text -> typed Config. Every key is documented in docs/input-reference.md.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "peridot/config/config.hpp"
#include "peridot/config/exodus_keys.hpp"
#include "peridot/config/material_reader.hpp"
#include "peridot/config/reader.hpp"
#include "peridot/config/yaml_text.hpp"
#include "peridot/geometry/mesh.hpp"
#include "peridot/loading/expression.hpp"

namespace peridot::config {

namespace {

const std::vector<std::string> kShapeKeys3 = {"box",   "cylinder",   "sphere",
                                              "union", "difference", "ogive"};
const std::vector<std::string> kShapeKeys2 = {"rectangle", "disk",  "annulus",   "polygon",
                                              "half_disk", "union", "difference"};
const std::vector<std::string>& shape_keys(int dim) {
  return dim == 2 ? kShapeKeys2 : kShapeKeys3;
}
std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
  return out;
}

geometry::ShapePtr parse_shape_node(const YAML::Node& node, const std::string& path,
                                    const std::string* file, YAML::Node out, int dim);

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

// Where text assigns ('=', '+=', ...: muParser evaluates an assignment and uses its value), the
// position of the '='; npos when it only compares ('==', '!=', '<=', '>=').
std::size_t assignment_in(const std::string& text) {
  for (std::size_t k = 0; k < text.size(); ++k) {
    if (text[k] != '=') continue;
    if (k + 1 < text.size() && text[k + 1] == '=') {
      ++k;  // ==
      continue;
    }
    const char prev = k ? text[k - 1] : ' ';
    if (prev != '<' && prev != '>' && prev != '!') return k;
  }
  return std::string::npos;
}

void check_expression(const MapReader& r, const YAML::Node& at, const std::string& key,
                      const std::string& text) {
  if (assignment_in(text) != std::string::npos)
    throw InputError(location_of(at, r.file(), r.key_path(key)),
                     fmt::format("expression '{}' assigns a value ('=' at character {}): an "
                                 "expression computes a value of x, y, z and t and cannot set "
                                 "one; to compare, write '=='",
                                 text, assignment_in(text) + 1));
  try {
    Expression e(text);
  } catch (const std::invalid_argument& err) {
    throw InputError(location_of(at, r.file(), r.key_path(key)),
                     fmt::format("expression '{}' does not parse: {} (variables: x, y, z, t)", text,
                                 err.what()));
  }
}

// Three expressions: a list [ex, ey, ez] (numbers or strings); in 2D [ex, ey] with ez = 0.
std::array<std::string, 3> expression_list(const MapReader& r, const std::string& key, int dim,
                                           std::array<SourceLoc, 3>* where = nullptr) {
  const YAML::Node v = r.node()[key];
  if (!v.IsSequence() || v.size() > 3 || v.size() < (dim == 2 ? 2u : 3u))
    r.fail(key, dim == 2 ? "expected a list of 2 (or 3) expressions [x, y]"
                         : "expected a list of 3 expressions [x, y, z]");
  std::array<std::string, 3> e = {"0", "0", "0"};
  YAML::Node rec(YAML::NodeType::Sequence);
  rec.SetStyle(YAML::EmitterStyle::Flow);
  for (std::size_t d = 0; d < v.size(); ++d) {
    e[d] = r.expression_text(v[d], key);
    check_expression(r, v[d], key, e[d]);
    if (where) (*where)[d] = location_of(v[d], r.file(), r.key_path(key));
    rec.push_back(e[d]);
  }
  r.record(key, rec);
  return e;
}

// Per-component expressions: a map {x: .., y: .., z: ..} (any subset) or a list of 3.
std::array<std::optional<std::string>, 3> component_expressions(const MapReader& r,
                                                                const std::string& key, int dim,
                                                                std::array<SourceLoc, 3>& where) {
  std::array<std::optional<std::string>, 3> e;
  const YAML::Node v = r.node()[key];
  if (v.IsSequence()) {
    const auto all = expression_list(r, key, dim, &where);
    for (int d = 0; d < static_cast<int>(v.size()); ++d) e[d] = all[d];
    return e;
  }
  MapReader m = r.map(key, {"x", "y", "z"});
  const char* names[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d)
    if (m.has(names[d])) {
      const YAML::Node c = m.node()[names[d]];
      e[d] = m.expression_text(c, names[d]);
      check_expression(m, c, names[d], *e[d]);
      m.record(names[d], YAML::Node(*e[d]));
      where[d] = location_of(c, m.file(), m.key_path(names[d]));
    }
  if (!e[0] && !e[1] && !e[2]) r.fail(key, "give at least one component (x, y or z)");
  return e;
}

// A 2D model's nodes stay in the x-y plane: a z component given to a velocity, displacement or
// body force must be 0 (a constant).
void check_plane_z(const MapReader& r, const std::string& key, int dim) {
  if (dim != 2) return;
  const YAML::Node v = r.node()[key];
  YAML::Node z;
  std::string path = r.key_path(key);
  if (v.IsSequence() && v.size() == 3) {
    z = v[2];
  } else if (v.IsMap() && v["z"].IsDefined()) {
    z = v["z"];
    path += ".z";
  } else {
    return;
  }
  const std::string text = z.IsScalar() ? z.Scalar() : std::string();
  const Expression e(text);
  if (e.uses_space() || e.uses_time() || e(0, 0, 0, 0) != 0)
    throw InputError(location_of(z, r.file(), path),
                     fmt::format("the model is 2D (discretization.dimension: 2): its nodes stay "
                                 "in the x-y plane, so the z component must be 0, got '{}'",
                                 text));
}

Target parse_target(const MapReader& r) {
  Target t;
  if (r.has("node_set")) t.node_set = r.string("node_set");
  if (r.has("block")) t.block = r.string("block");
  if (t.node_set.empty() == t.block.empty())
    throw InputError(r.loc(), "give exactly one of 'node_set' or 'block'");
  return t;
}

template <class T>
std::vector<std::string> names_of(const std::vector<T>& v) {
  std::vector<std::string> n;
  for (const auto& x : v) n.push_back(x.name);
  return n;
}

void check_target(const Config& c, const Target& t, const SourceLoc& loc) {
  if (!t.node_set.empty()) {
    const auto names = names_of(c.node_sets);
    if (std::find(names.begin(), names.end(), t.node_set) == names.end())
      throw InputError(loc, fmt::format("no node set named '{}'{}", t.node_set,
                                        did_you_mean(t.node_set, names)));
  } else {
    const auto names = names_of(c.blocks);
    if (std::find(names.begin(), names.end(), t.block) == names.end())
      throw InputError(loc,
                       fmt::format("no block named '{}'{}", t.block, did_you_mean(t.block, names)));
  }
}

// discretization.periodic: a list of axes ([x, y, z], any subset), or a map of them and the
// cell's strain rate ({axes: [x, y, z], strain_rate: 250}).
void read_periodic(const MapReader& d, config::Discretization& disc) {
  YAML::Node axes = d.value("periodic");
  std::string key = d.key_path("periodic");
  disc.periodic_loc = d.loc("periodic");
  if (axes.IsMap()) {
    MapReader p = d.map("periodic", {"axes", "strain_rate"});
    if (!p.has("axes"))
      p.fail("axes", "required key is missing (expected a list of axes, as [x, y, z])");
    disc.periodic_strain_rate = p.number("strain_rate", 0.0);
    axes = p.value("axes");
    key = p.key_path("axes");
    disc.periodic_loc = p.loc("axes");
  }
  if (!axes.IsSequence() || axes.size() == 0)
    throw InputError(disc.periodic_loc, "expected a list of axes, as [x, y, z] or [x]");
  YAML::Node list(YAML::NodeType::Sequence);
  for (const auto& a : axes) {
    const SourceLoc at = location_of(a, d.file(), key);
    const std::string name = a.IsScalar() ? a.Scalar() : std::string();
    const int axis = name == "x" ? 0 : name == "y" ? 1 : name == "z" ? 2 : -1;
    if (axis < 0)
      throw InputError(at, fmt::format("expected x, y or z, got {}",
                                       a.IsScalar() ? "'" + name + "'"
                                                    : std::string(a.IsMap() ? "a map" : "a list")));
    if (disc.periodic[static_cast<std::size_t>(axis)])
      throw InputError(at, fmt::format("axis {} is listed twice", name));
    if (axis == 2 && disc.dimension == 2)
      throw InputError(at,
                       "a 2D model (dimension: 2) has one layer of nodes in z: only x and y can "
                       "be periodic");
    disc.periodic[static_cast<std::size_t>(axis)] = true;
    list.push_back(name);
  }
  YAML::Node rec(YAML::NodeType::Map);
  rec["axes"] = list;
  rec["strain_rate"] = disc.periodic_strain_rate;
  d.record("periodic", rec);
}

YAML::Node sequence_at(const MapReader& top, const std::string& key) {
  if (!top.has(key)) return YAML::Node(YAML::NodeType::Sequence);
  const YAML::Node v = top.node()[key];
  if (!v.IsSequence())
    throw InputError(top.loc(key), "expected a list (entries starting with '-')");
  return v;
}

// A Coulomb friction coefficient: finite and >= 0 (fallback when absent).
double friction_coefficient(const MapReader& r, double fallback = 0) {
  const double mu = r.number("friction", fallback);
  if (!(mu >= 0))
    r.fail("friction", fmt::format("expected a friction coefficient >= 0, got {}", mu));
  return mu;
}

// contact, walls, indenters (after blocks: they name blocks).
void parse_contact_and_surfaces(const MapReader& top, Config& c) {
  const auto blocks = names_of(c.blocks);
  auto check_block = [&](const MapReader& r, const std::string& key, const std::string& name) {
    if (std::find(blocks.begin(), blocks.end(), name) == blocks.end())
      r.fail(key, fmt::format("no block named '{}'{}", name, did_you_mean(name, blocks)));
  };
  if (top.has("contact")) {
    MapReader r = top.map("contact", {"form", "radius", "spring_constant", "search_radius",
                                      "search_every", "horizon", "pairs", "bonded", "friction"});
    Contact& k = c.contact;
    k.enabled = true;
    k.loc = r.loc();
    const std::string form = r.string("form", "peridigm");
    if (form != "peridigm" && form != "pmb")
      r.fail("form", fmt::format("expected 'peridigm' or 'pmb', got '{}'{}", form,
                                 did_you_mean(form, {"peridigm", "pmb"})));
    k.pmb_form = form == "pmb";
    k.radius = r.positive("radius");
    k.spring_constant = r.positive("spring_constant");
    k.search_radius = r.positive("search_radius", 1.5 * k.radius);
    if (!(k.search_radius > k.radius))
      r.fail("search_radius", fmt::format("expected a search radius larger than the contact "
                                          "radius ({}), got {}",
                                          k.radius, k.search_radius));
    k.search_every = r.integer("search_every", 10, 1);
    k.horizon = r.optional_positive("horizon");
    if (r.has("bonded")) {
      const YAML::Node v = r.value("bonded");
      if (!v.IsScalar() || !YAML::convert<bool>::decode(v, k.bonded))
        r.fail("bonded", "expected true or false");
    }
    r.record("bonded", YAML::Node(k.bonded));
    k.friction = friction_coefficient(r);
    YAML::Node rec(YAML::NodeType::Sequence);
    if (r.has("pairs")) {
      const YAML::Node p = r.node()["pairs"];
      if (!p.IsSequence() || p.size() == 0)
        r.fail("pairs", "expected a list of block pairs [[a, b], ...]");
      for (std::size_t i = 0; i < p.size(); ++i) {
        // [a, b], or {blocks: [a, b], friction: mu} for a pair's own friction coefficient.
        YAML::Node names = p[i];
        double mu = k.friction;
        if (p[i].IsMap()) {
          YAML::Node o(YAML::NodeType::Map);
          MapReader q(p[i], fmt::format("{}[{}]", r.key_path("pairs"), i), r.file(), o,
                      {"blocks", "friction"});
          if (!q.has("blocks")) q.fail("blocks", "required key is missing (expected [a, b])");
          mu = friction_coefficient(q, k.friction);
          names.reset(q.value("blocks"));  // rebinds (operator= would overwrite the pair's node)
        }
        if (!names.IsSequence() || names.size() != 2 || !names[0].IsScalar() ||
            !names[1].IsScalar())
          throw InputError(location_of(names, r.file(), r.key_path("pairs")),
                           fmt::format("pair {}: expected two block names [a, b] or {{blocks: "
                                       "[a, b], friction: mu}}",
                                       i));
        k.pairs.push_back({names[0].Scalar(), names[1].Scalar()});
        k.pair_friction.push_back(mu);
        for (const auto& name : k.pairs.back())
          if (std::find(blocks.begin(), blocks.end(), name) == blocks.end())
            throw InputError(
                location_of(p[i], r.file(), r.key_path("pairs")),
                fmt::format("pair {}: no block named '{}'{}", i, name, did_you_mean(name, blocks)));
        for (const auto& b : c.blocks)
          if (b.rigid && k.pairs.back()[0] == b.name && k.pairs.back()[1] == b.name)
            throw InputError(
                location_of(p[i], r.file(), r.key_path("pairs")),
                fmt::format("pair {}: block '{}' is rigid and has no self-contact", i, b.name));
      }
    } else {
      for (std::size_t a = 0; a < c.blocks.size(); ++a)
        for (std::size_t b = a + 1; b < c.blocks.size(); ++b) {
          k.pairs.push_back({c.blocks[a].name, c.blocks[b].name});
          k.pair_friction.push_back(k.friction);
        }
    }
    for (std::size_t i = 0; i < k.pairs.size(); ++i) {
      const auto& p = k.pairs[i];
      YAML::Node q(YAML::NodeType::Sequence);
      q.SetStyle(YAML::EmitterStyle::Flow);
      q.push_back(p[0]);
      q.push_back(p[1]);
      if (k.pair_friction[i] == k.friction) {
        rec.push_back(q);
      } else {
        YAML::Node m(YAML::NodeType::Map);
        m.SetStyle(YAML::EmitterStyle::Flow);
        m["blocks"] = q;
        m["friction"] = k.pair_friction[i];
        rec.push_back(m);
      }
    }
    r.record("pairs", rec);
  }
  std::set<std::string> taken;
  for (const auto& b : c.blocks) taken.insert(b.name);
  for (const auto& n : c.node_sets) taken.insert(n.name);
  for (const char* key : {"walls", "indenters"}) {
    const bool sphere = std::string(key) == "indenters";
    const YAML::Node list = sequence_at(top, key);
    YAML::Node seq(YAML::NodeType::Sequence);
    for (std::size_t i = 0; i < list.size(); ++i) {
      YAML::Node o(YAML::NodeType::Map);
      MapReader r(list[i], fmt::format("{}[{}]", key, i), top.file(), o,
                  sphere ? std::vector<std::string>{"name", "center", "radius", "stiffness",
                                                    "blocks", "friction"}
                         : std::vector<std::string>{"name", "point", "normal", "stiffness",
                                                    "blocks", "friction"});
      Surface sf;
      sf.sphere = sphere;
      sf.loc = r.loc();
      sf.name = r.string("name");
      if (!taken.insert(sf.name).second)
        r.fail("name", fmt::format("the name '{}' is already used by a block, node set, wall or "
                                   "indenter (history columns are named after it)",
                                   sf.name));
      const std::string pos = sphere ? "center" : "point";
      if (!r.has(pos)) r.fail(pos, "required key is missing (expected [x, y, z] expressions of t)");
      sf.position = expression_list(r, pos, c.discretization.dimension, &sf.position_loc);
      for (const auto& e : sf.position)
        if (Expression(e).uses_space())
          r.fail(pos, fmt::format("'{}': a surface's position depends on t only", e));
      if (sphere) {
        sf.radius = r.positive("radius");
      } else {
        const Vec3 n = r.vec3("normal", c.discretization.dimension);
        if (norm(n) == 0) r.fail("normal", "the normal must not be the zero vector");
        sf.normal = (1.0 / norm(n)) * n;
      }
      sf.stiffness = r.positive("stiffness");
      sf.friction = friction_coefficient(r);
      if (r.has("blocks")) {
        const YAML::Node b = r.node()["blocks"];
        if (!b.IsSequence() || b.size() == 0) r.fail("blocks", "expected a list of block names");
        for (const auto& x : b) {
          check_block(r, "blocks", x.Scalar());
          sf.blocks.push_back(x.Scalar());
        }
        r.record("blocks", b);
      }
      c.surfaces.push_back(std::move(sf));
      seq.push_back(o);
    }
    if (list.size()) top.record(key, seq);
  }
}

// solver type quasi_static: load steps over the load parameter t, equilibrium solves, bond
// failure between them. Needs displacement conditions (a load to follow and no rigid motion),
// takes no velocity.
void parse_quasi_static(const MapReader& s, Config& c) {
  Solver& q = c.solver;
  for (const char* k : {"time_step", "safety_factor"})
    if (s.has(k))
      s.fail(k,
             "a quasi-static run has no time step: give steps (load steps) and optionally "
             "final_time (the last value of the load parameter t)");
  if (!s.has("steps"))
    s.fail("steps", "required key is missing (expected the number of load steps, an integer >= 1)");
  q.steps = s.optional_integer("steps", 1);
  q.final_time = s.positive("final_time", 1.0);
  q.steps_loc = s.loc("steps");
  q.final_time_loc = s.loc("final_time");
  q.method = s.string("method", "relaxation");
  q.method_loc = s.loc("method");
  if (q.method != "relaxation" && q.method != "newton")
    s.fail("method", fmt::format("expected 'relaxation' or 'newton', got '{}'{}", q.method,
                                 did_you_mean(q.method, {"relaxation", "newton"})));
  q.linear_solver = s.string("linear_solver", "ldlt");
  if (q.linear_solver != "ldlt" && q.linear_solver != "cg")
    s.fail("linear_solver", fmt::format("expected 'ldlt' or 'cg', got '{}'{}", q.linear_solver,
                                        did_you_mean(q.linear_solver, {"ldlt", "cg"})));
  q.tolerance = s.positive("tolerance", 1e-6);
  if (q.tolerance >= 1)
    s.fail("tolerance", fmt::format("expected a value < 1, got {}", q.tolerance));
  q.max_iterations = s.integer("max_iterations", 0, 1);
  q.max_break_passes = s.integer("max_break_passes", 100, 1);
  q.density_factor = s.positive("density_factor", 1.5);
  // Keys of the other method would be ignored: refuse them.
  if (q.method != "newton" && s.has("linear_solver"))
    s.fail("linear_solver", "applies to method newton only");
  if (q.method != "relaxation" && s.has("density_factor"))
    s.fail("density_factor", "applies to method relaxation only");
  if (s.has("break_during_relaxation")) {
    q.break_during_relaxation = s.positive("break_during_relaxation", 1e-3);
    if (q.break_during_relaxation >= 1)
      s.fail("break_during_relaxation",
             fmt::format("expected a relative residual < 1, got {}", q.break_during_relaxation));
    if (q.method != "relaxation")
      s.fail("break_during_relaxation", "applies to method relaxation only");
  }
  const std::string on_failure = s.string("on_failure", "stop");
  if (on_failure != "stop" && on_failure != "continue")
    s.fail("on_failure", fmt::format("expected 'stop' or 'continue', got '{}'{}", on_failure,
                                     did_you_mean(on_failure, {"stop", "continue"})));
  q.stop_on_failure = on_failure == "stop";
  bool displacement = false;
  for (const auto& bc : c.boundary_conditions) {
    if (bc.kind == BoundaryCondition::Kind::Velocity)
      throw InputError(bc.loc,
                       "a quasi-static run prescribes displacements, not velocities: give "
                       "'displacement' as a function of the load parameter t");
    displacement |= bc.kind == BoundaryCondition::Kind::Displacement;
  }
  for (const auto& ic : c.initial_conditions)
    if (ic.kind == InitialCondition::Kind::Velocity)
      throw InputError(ic.loc, "a quasi-static run has no velocity: give no initial velocity");
  if (!displacement)
    throw InputError(s.loc(),
                     "a quasi-static run needs at least one prescribed displacement "
                     "(boundary_conditions with 'displacement'): without one the body is free "
                     "to move as a rigid body and no load is applied");
}

}  // namespace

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

  // discretization
  {
    MapReader d = top.map("discretization", {"spacing", "horizon_factor", "horizon", "jitter",
                                             "seed", "dimension", "thickness", "plane",
                                             "partial_volume", "surface_correction", "periodic"});
    auto& disc = c.discretization;
    disc.dimension = static_cast<int>(d.integer("dimension", 3, 2));
    if (disc.dimension != 2 && disc.dimension != 3)
      d.fail("dimension", fmt::format("expected 2 or 3, got {}", disc.dimension));
    if (disc.dimension == 2) {
      disc.thickness = d.positive("thickness");
      disc.thickness_loc = d.loc("thickness");
      const std::string plane = d.string("plane", "stress");
      if (plane != "stress" && plane != "strain")
        d.fail("plane", fmt::format("expected 'stress' or 'strain', got '{}'{}", plane,
                                    did_you_mean(plane, {"stress", "strain"})));
      disc.plane_strain = plane == "strain";
    } else {
      for (const char* k : {"thickness", "plane"})
        if (d.has(k)) d.fail(k, "only for 2D models (dimension: 2)");
    }
    const std::string pv = d.string("partial_volume", "none");
    if (pv != "none" && pv != "linear" && pv != "overlap")
      d.fail("partial_volume", fmt::format("expected 'none', 'linear' or 'overlap', got '{}'{}", pv,
                                           did_you_mean(pv, {"none", "linear", "overlap"})));
    disc.partial_volume = pv == "linear"    ? Discretization::PartialVolume::Linear
                          : pv == "overlap" ? Discretization::PartialVolume::Overlap
                                            : Discretization::PartialVolume::None;
    if (d.has("surface_correction")) {
      const YAML::Node sc = d.node()["surface_correction"];
      bool on = false;
      if (!sc.IsScalar() || !YAML::convert<bool>::decode(sc, on))
        d.fail("surface_correction", "expected true or false");
      disc.surface_correction = on;
    }
    d.record("surface_correction", YAML::Node(disc.surface_correction));
    c.discretization.spacing = d.positive("spacing");
    c.discretization.horizon_factor = d.positive("horizon_factor", 3.015);
    c.discretization.horizon = d.optional_positive("horizon");
    c.discretization.spacing_loc = d.loc("spacing");
    c.discretization.horizon_loc = d.loc(d.has("horizon") ? "horizon" : "horizon_factor");
    c.discretization.jitter = d.number("jitter", 0.0);
    if (c.discretization.jitter < 0 || c.discretization.jitter >= 0.5)
      d.fail("jitter", fmt::format("expected a fraction of the spacing in [0, 0.5), got {}",
                                   c.discretization.jitter));
    c.discretization.seed = static_cast<std::uint64_t>(d.integer("seed", 1, 0));
    if (d.has("periodic")) read_periodic(d, disc);
  }

  // materials
  {
    if (!top.has("materials")) top.fail("materials", "required key is missing (expected a map)");
    const YAML::Node& mats = top.node()["materials"];
    if (!mats.IsMap() || mats.size() == 0)
      throw InputError(top.loc("materials"), "expected a map of named materials");
    YAML::Node mout(YAML::NodeType::Map);
    top.record("materials", mout);
    for (auto it = mats.begin(); it != mats.end(); ++it) {
      const std::string name = it->first.Scalar();
      YAML::Node o(YAML::NodeType::Map);
      top.out()["materials"][name] = o;
      MaterialParams p = read_material(it->second, name, file, top.out()["materials"][name]);
      c.materials.push_back(std::move(p));
    }
  }

  // blocks
  {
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
          if (n.has("group") && blk.mesh_group.empty())
            n.fail("group", "the group's name is empty");
        }
      }
      blk.spacing = b.positive("spacing", c.discretization.spacing);
      const double h = c.discretization.horizon ? *c.discretization.horizon
                                                : c.discretization.horizon_factor * blk.spacing;
      blk.spacing_loc = b.has("spacing") ? b.loc("spacing") : c.discretization.spacing_loc;
      blk.horizon_loc = b.has("horizon") ? b.loc("horizon") : c.discretization.horizon_loc;
      blk.horizon = b.positive("horizon", h);
      if (b.has("rigid") && (!b.value("rigid").IsScalar() ||
                             !YAML::convert<bool>::decode(b.value("rigid"), blk.rigid)))
        b.fail("rigid", "expected true or false");
      b.record("rigid", YAML::Node(blk.rigid));
      c.blocks.push_back(std::move(blk));
      seq.push_back(o);
    }
    top.record("blocks", seq);
  }

  // precracks
  {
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
        c.precracks.push_back(
            {{a.x, a.y, -1.0}, {b.x - a.x, b.y - a.y, 0.0}, {0, 0, 2.0}, e.loc()});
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

  // node sets
  if (top.has("node_sets")) {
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
      MapReader r(it->second, "node_sets." + ns.name, file, top.out()["node_sets"][ns.name],
                  allowed);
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
          return b.mesh && (ns.blocks.empty() || std::find(ns.blocks.begin(), ns.blocks.end(),
                                                           b.name) != ns.blocks.end());
        });
        if (!any)
          r.fail("mesh_set", ns.blocks.empty() ? "no block reads a mesh (nodes: {mesh: ...})"
                                               : "none of the node set's blocks reads a mesh "
                                                 "(nodes: {mesh: ...})");
      }
      c.node_sets.push_back(std::move(ns));
    }
  }

  // no-fail regions: node sets whose bonds never break
  if (top.has("no_fail")) {
    const YAML::Node& v = top.node()["no_fail"];
    if (!v.IsSequence() || v.size() == 0)
      top.fail("no_fail", "expected a list of node set names, e.g. [grips, load_point]");
    const auto names = names_of(c.node_sets);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string name = v[i].IsScalar() ? v[i].Scalar() : std::string();
      if (std::find(names.begin(), names.end(), name) == names.end())
        throw InputError(location_of(v[i], file, fmt::format("no_fail[{}]", i)),
                         name.empty() ? std::string("expected a node set name")
                                      : fmt::format("no node set named '{}'{}", name,
                                                    did_you_mean(name, names)));
      c.no_fail.push_back(name);
    }
    top.record("no_fail", v);
  }

  // interfaces: the bonds between two blocks
  {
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

  // initial conditions
  {
    const YAML::Node ics = sequence_at(top, "initial_conditions");
    YAML::Node seq(YAML::NodeType::Sequence);
    for (std::size_t i = 0; i < ics.size(); ++i) {
      YAML::Node o(YAML::NodeType::Map);
      MapReader r(ics[i], fmt::format("initial_conditions[{}]", i), file, o,
                  {"node_set", "block", "velocity", "displacement"});
      const Target t = parse_target(r);
      check_target(c, t, r.loc(t.node_set.empty() ? "block" : "node_set"));
      if (!r.has("velocity") && !r.has("displacement"))
        throw InputError(r.loc(), "give 'velocity' and/or 'displacement' ([x, y, z] expressions)");
      for (const char* key : {"velocity", "displacement"})
        if (r.has(key)) {
          InitialCondition ic;
          ic.kind = std::string(key) == "velocity" ? InitialCondition::Kind::Velocity
                                                   : InitialCondition::Kind::Displacement;
          ic.target = t;
          ic.expr = expression_list(r, key, c.discretization.dimension, &ic.expr_loc);
          check_plane_z(r, key, c.discretization.dimension);
          ic.loc = r.loc(key);
          c.initial_conditions.push_back(ic);
        }
      seq.push_back(o);
    }
    if (ics.size()) top.record("initial_conditions", seq);
  }

  // boundary conditions
  {
    const YAML::Node bcs = sequence_at(top, "boundary_conditions");
    YAML::Node seq(YAML::NodeType::Sequence);
    for (std::size_t i = 0; i < bcs.size(); ++i) {
      YAML::Node o(YAML::NodeType::Map);
      MapReader r(bcs[i], fmt::format("boundary_conditions[{}]", i), file, o,
                  {"node_set", "block", "velocity", "displacement", "body_force",
                   "temperature_change", "pressure", "facing"});
      const Target t = parse_target(r);
      check_target(c, t, r.loc(t.node_set.empty() ? "block" : "node_set"));
      int kinds = 0;
      // A condition given by one expression of x, y, z and t (a pressure, a temperature change).
      auto scalar_condition = [&](BoundaryCondition::Kind kind, const char* key) {
        BoundaryCondition bc;
        bc.kind = kind;
        bc.target = t;
        const YAML::Node v = r.node()[key];
        bc.expr[0] = r.expression_text(v, key);
        check_expression(r, v, key, *bc.expr[0]);
        bc.expr_loc[0] = r.loc(key);
        r.record(key, YAML::Node(*bc.expr[0]));
        bc.loc = r.loc(key);
        return bc;
      };
      if (r.has("facing") && !r.has("pressure"))
        r.fail("facing", "applies to 'pressure' only (it picks the surface facets it pushes on)");
      if (r.has("pressure")) {
        // A pressure acts on the set's surface facets, the other conditions on all its nodes:
        // one entry holds one of them.
        for (const char* other : {"velocity", "displacement", "body_force", "temperature_change"})
          if (r.has(other))
            r.fail("pressure", fmt::format("a pressure acts on the set's surface facets and '{}' "
                                           "on all its nodes: give them in two entries",
                                           other));
        ++kinds;
        BoundaryCondition bc = scalar_condition(BoundaryCondition::Kind::Pressure, "pressure");
        if (r.has("facing")) {
          const Vec3 f = r.vec3("facing", c.discretization.dimension);
          const bool zero = c.discretization.dimension == 2 ? f.x == 0 && f.y == 0 : norm(f) == 0;
          if (zero)
            r.fail("facing", c.discretization.dimension == 2
                                 ? "expected a direction with a nonzero x or y component (a 2D "
                                   "model's facets face +-x and +-y)"
                                 : "expected a direction, got the zero vector");
          bc.facing = f;
        }
        c.boundary_conditions.push_back(bc);
      }
      if (r.has("temperature_change")) {
        ++kinds;
        c.boundary_conditions.push_back(
            scalar_condition(BoundaryCondition::Kind::Temperature, "temperature_change"));
      }
      for (const char* key : {"velocity", "displacement", "body_force"})
        if (r.has(key)) {
          ++kinds;
          BoundaryCondition bc;
          const std::string k = key;
          bc.kind = k == "velocity"       ? BoundaryCondition::Kind::Velocity
                    : k == "displacement" ? BoundaryCondition::Kind::Displacement
                                          : BoundaryCondition::Kind::BodyForce;
          bc.target = t;
          bc.expr = component_expressions(r, key, c.discretization.dimension, bc.expr_loc);
          check_plane_z(r, key, c.discretization.dimension);
          bc.loc = r.loc(key);
          c.boundary_conditions.push_back(bc);
        }
      if (kinds == 0)
        throw InputError(r.loc(),
                         "give one of 'velocity', 'displacement', 'body_force', "
                         "'temperature_change' or 'pressure'");
      if (r.has("velocity") && r.has("displacement"))
        r.fail("displacement",
               "a condition prescribes velocity or displacement, not both; "
               "use two entries for different components");
      seq.push_back(o);
    }
    if (bcs.size()) top.record("boundary_conditions", seq);
  }

  // solver
  {
    MapReader s = top.map("solver", {"type", "final_time", "time_step", "steps", "safety_factor",
                                     "allow_unstable_time_step", "method", "tolerance",
                                     "max_iterations", "max_break_passes", "linear_solver",
                                     "density_factor", "on_failure", "break_during_relaxation"});
    c.solver.loc = s.loc();
    c.solver.type = s.string("type", "explicit");
    if (c.solver.type != "explicit" && c.solver.type != "quasi_static")
      s.fail("type",
             fmt::format("unknown solver type '{}'{}; known: explicit, quasi_static", c.solver.type,
                         did_you_mean(c.solver.type, {"explicit", "quasi_static"})));
    if (c.solver.type == "quasi_static") {
      parse_quasi_static(s, c);
    } else {
      for (const char* k :
           {"method", "tolerance", "max_iterations", "max_break_passes", "linear_solver",
            "density_factor", "on_failure", "break_during_relaxation"})
        if (s.has(k)) s.fail(k, "applies to solver type quasi_static only");
      c.solver.final_time = s.optional_positive("final_time");
      c.solver.time_step = s.optional_positive("time_step");
      c.solver.steps = s.optional_integer("steps", 1);
      c.solver.final_time_loc = s.loc("final_time");
      c.solver.time_step_loc = s.loc("time_step");
      c.solver.steps_loc = s.loc("steps");
      c.solver.safety_factor = s.positive("safety_factor", 0.8);
      if (s.has("allow_unstable_time_step") &&
          (!s.value("allow_unstable_time_step").IsScalar() ||
           !YAML::convert<bool>::decode(s.value("allow_unstable_time_step"),
                                        c.solver.allow_unstable_time_step)))
        s.fail("allow_unstable_time_step", "expected true or false");
      s.record("allow_unstable_time_step", YAML::Node(c.solver.allow_unstable_time_step));
      if (c.solver.safety_factor > 1.0)
        s.fail("safety_factor",
               fmt::format("expected a value in (0, 1], got {}", c.solver.safety_factor));
      const int given =
          (c.solver.final_time ? 1 : 0) + (c.solver.time_step ? 1 : 0) + (c.solver.steps ? 1 : 0);
      if (!c.solver.final_time && !(c.solver.time_step && c.solver.steps))
        throw InputError(s.loc(),
                         "give final_time (with optional time_step or steps), or "
                         "time_step and steps");
      if (given == 3)
        throw InputError(s.loc(),
                         "final_time, time_step and steps together over-determine the "
                         "run: give two of them at most");
    }
  }

  parse_contact_and_surfaces(top, c);
  for (const auto& bc : c.boundary_conditions)
    for (const auto& b : c.blocks)
      if (b.rigid && bc.target.block == b.name && bc.kind != BoundaryCondition::Kind::BodyForce &&
          bc.kind != BoundaryCondition::Kind::Pressure)
        throw InputError(bc.loc, fmt::format("block '{}' is rigid: it takes body forces and "
                                             "pressures but no prescribed velocity, "
                                             "displacement or temperature",
                                             b.name));

  // output
  {
    Output& o = c.output;
    const bool qs = c.solver.type == "quasi_static";  // per load step: every step, every 10th
    if (qs) {
      o.fields_every = 10;
      o.history_every = 1;
    }
    o.fields_loc = top.loc("output");
    if (top.has("output")) {
      MapReader r = top.map(
          "output", {"directory", "format", "fields", "history", "checkpoint", "fragments"});
      o.fields_loc = r.loc("fields");
      o.directory = r.string("directory", "out");
      if (o.directory.empty()) r.fail("directory", "expected a folder name, got an empty string");
      read_output_format(r, o);
      if (r.has("fields")) {
        MapReader f = r.map("fields", {"every"});
        o.fields_every = f.integer("every", qs ? 10 : 100, 1);
        o.fields_loc = f.loc("every");
      }
      if (r.has("history")) {
        MapReader h = r.map("history", {"every"});
        o.history_every = h.integer("every", qs ? 1 : 10, 1);
      }
      if (r.has("fragments")) {
        MapReader fr = r.map("fragments", {"every", "max_damage"});
        o.fragments_every = fr.integer("every", o.fields_every, 1);
        o.fragments_max_damage = fr.number("max_damage", 0.5);
        if (!(o.fragments_max_damage > 0 && o.fragments_max_damage <= 1))
          fr.fail("max_damage", fmt::format("expected a damage in (0, 1] (nodes at or above it "
                                            "are dust), got {}",
                                            o.fragments_max_damage));
        o.fragments_loc = r.loc("fragments");
      }
      if (r.has("checkpoint")) {
        MapReader k = r.map("checkpoint", {"every", "wall_minutes", "keep"});
        o.checkpoint_every = k.integer("every", 0, 0);
        o.checkpoint_wall_minutes = k.number("wall_minutes", 0.0);
        if (!(o.checkpoint_wall_minutes >= 0) || !std::isfinite(o.checkpoint_wall_minutes))
          k.fail("wall_minutes", fmt::format("expected minutes >= 0 (0: not by wall time), got {}",
                                             o.checkpoint_wall_minutes));
        o.checkpoint_keep = k.integer("keep", 2, 1);
        if (!o.checkpoints())
          k.fail("every", "a checkpoint section needs every (steps) or wall_minutes above 0");
      }
    }
    YAML::Node rec(YAML::NodeType::Map);
    rec["directory"] = o.directory;
    if (o.exodus || !o.vtu) rec["format"] = output_format_record(o);
    rec["fields"]["every"] = o.fields_every;
    rec["history"]["every"] = o.history_every;
    if (o.fragments_every > 0) {
      rec["fragments"]["every"] = o.fragments_every;
      rec["fragments"]["max_damage"] = o.fragments_max_damage;
    }
    if (o.checkpoints()) {
      rec["checkpoint"]["every"] = o.checkpoint_every;
      rec["checkpoint"]["wall_minutes"] = o.checkpoint_wall_minutes;
      rec["checkpoint"]["keep"] = o.checkpoint_keep;
    }
    top.record("output", rec);
  }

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
