// The deck's loads: initial and boundary conditions (expressions of x, y, z and t) and their
// targets.
#include <fmt/format.h>

#include <algorithm>

#include "peridot/loading/expression.hpp"

#include "peridot/config/deck_sections.hpp"

namespace peridot::config::deck {

namespace {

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

Target parse_target(const MapReader& r) {
  Target t;
  if (r.has("node_set")) t.node_set = r.string("node_set");
  if (r.has("block")) t.block = r.string("block");
  if (t.node_set.empty() == t.block.empty())
    throw InputError(r.loc(), "give exactly one of 'node_set' or 'block'");
  return t;
}

}  // namespace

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
                                           std::array<SourceLoc, 3>* where) {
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

void read_initial_conditions(const MapReader& top, Config& c) {
  const std::string* file = top.file();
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

void read_boundary_conditions(const MapReader& top, Config& c) {
  const std::string* file = top.file();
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

// A rigid block takes body forces and pressures only (after contact and surfaces).
void check_rigid_conditions(const Config& c) {
  for (const auto& bc : c.boundary_conditions)
    for (const auto& b : c.blocks)
      if (b.rigid && bc.target.block == b.name && bc.kind != BoundaryCondition::Kind::BodyForce &&
          bc.kind != BoundaryCondition::Kind::Pressure)
        throw InputError(bc.loc, fmt::format("block '{}' is rigid: it takes body forces and "
                                             "pressures but no prescribed velocity, "
                                             "displacement or temperature",
                                             b.name));
}

}  // namespace peridot::config::deck
