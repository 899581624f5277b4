// The deck's contact section, walls and indenters (after blocks: they name blocks).
#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "peridot/loading/expression.hpp"

#include "peridot/config/deck_sections.hpp"

namespace peridot::config::deck {

namespace {

// A Coulomb friction coefficient: finite and >= 0 (fallback when absent).
double friction_coefficient(const MapReader& r, double fallback = 0) {
  const double mu = r.number("friction", fallback);
  if (!(mu >= 0))
    r.fail("friction", fmt::format("expected a friction coefficient >= 0, got {}", mu));
  return mu;
}

}  // namespace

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

}  // namespace peridot::config::deck
