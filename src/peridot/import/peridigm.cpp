// The Peridigm deck's model as a Peridot deck: the discretization (Exodus, Text File,
// PdQuickGrid), bond filters, blocks, materials and damage models; the reading helpers. The
// conditions, solver, contact and output are in peridigm_conditions.cpp.
#include "peridot/import/peridigm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "peridot/import/peridigm_internal.hpp"
#include "peridot/loading/expression.hpp"

namespace peridot::peridigm {

namespace fs = std::filesystem;

// ---- reading helpers ----

void Ctx::fail(const Param& p, const std::string& message) const {
  throw InputError(SourceLoc{file, p.line, 0, p.path}, message);
}

const Param& Ctx::require(const Param& l, const std::string& name) const {
  const Param* p = l.find(name);
  if (!p) fail(l, fmt::format("required parameter '{}' is missing", name));
  return *p;
}

const std::string& Ctx::text(const Param& p) const {
  if (p.is_list) fail(p, "expected a value, got a parameter list");
  return p.value;
}

const Param& Ctx::list(const Param& p) const {
  if (!p.is_list) fail(p, fmt::format("expected a parameter list, got the value '{}'", p.value));
  return p;
}

double Ctx::number(const Param& p) const {
  const std::string& t = text(p);
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  while (end && *end && std::isspace(static_cast<unsigned char>(*end))) ++end;
  if (t.empty() || !end || *end || !std::isfinite(v))
    fail(p, fmt::format("expected a number, got '{}'", t));
  return v;
}

int Ctx::integer(const Param& p) const {
  const double v = number(p);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    fail(p, fmt::format("expected a whole number, got '{}'", p.value));
  return static_cast<int>(v);
}

bool Ctx::boolean(const Param& p) const {
  std::string t = tidy(text(p));
  if (t == "TRUE" || t == "1") return true;
  if (t == "FALSE" || t == "0") return false;
  fail(p, fmt::format("expected true or false, got '{}'", p.value));
}

void Ctx::all_read(const Param& l) const {
  for (const Param& c : l.children)
    if (!c.used)
      fail(c,
           "Peridot has no equivalent of this parameter here, so the importer cannot map it "
           "(docs/coming-from-peridigm.md lists what maps); remove it or change the deck");
}

std::string Ctx::path_for_output(const std::string& relative) const {
  fs::path p = fs::path(relative).is_absolute() ? fs::path(relative) : deck_dir / relative;
  p = fs::absolute(p).lexically_normal();
  const fs::path rel = p.lexically_relative(fs::absolute(out_dir).lexically_normal());
  return rel.empty() ? p.string() : rel.string();
}

std::string tidy(const std::string& name) {
  std::string s = name;
  const auto b = s.find_first_not_of(' ');
  const auto e = s.find_last_not_of(' ');
  s = b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  for (char& c : s)
    c = c == ' ' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string slug(const std::string& name) {
  std::string s;
  for (char c : name) {
    const bool alnum = std::isalnum(static_cast<unsigned char>(c)) != 0;
    if (alnum)
      s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (!s.empty() && s.back() != '_')
      s += '_';
  }
  while (!s.empty() && s.back() == '_') s.pop_back();
  return s.empty() ? "unnamed" : s;
}

std::string expression(const Ctx& ctx, const Param& p) {
  std::string t = ctx.text(p);
  // RTC bodies may read "value = EXPR;": the expression is EXPR.
  const auto first = t.find_first_not_of(" \t");
  if (first != std::string::npos && t.compare(first, 5, "value") == 0) {
    const auto eq = t.find('=', first + 5);
    if (eq != std::string::npos && t.find_first_not_of(" \t", first + 5) == eq &&
        (eq + 1 >= t.size() || t[eq + 1] != '='))
      t = t.substr(eq + 1);
  }
  while (!t.empty() && (t.back() == ';' || std::isspace(static_cast<unsigned char>(t.back()))))
    t.pop_back();
  if (t.find(';') != std::string::npos)
    ctx.fail(p, fmt::format("'{}' is a program of several statements; Peridot's expressions are "
                            "one formula of x, y, z and t",
                            p.value));
  try {
    Expression e(t);
    (void)e;
  } catch (const std::exception& err) {
    ctx.fail(p,
             fmt::format("the expression '{}' has no Peridot equivalent: {}", p.value, err.what()));
  }
  const auto b = t.find_first_not_of(" \t");
  return b == std::string::npos ? t : t.substr(b);
}

YAML::Node num(double v) {
  return YAML::Node(fmt::format("{}", v));
}

namespace {

YAML::Node vec(double x, double y, double z) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.push_back(num(x));
  n.push_back(num(y));
  n.push_back(num(z));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

// ---- discretization ----

TextNodes read_text_nodes(const Ctx& ctx, const Param& at, const fs::path& path) {
  std::ifstream in(path);
  if (!in) ctx.fail(at, fmt::format("cannot read the node file '{}'", path.string()));
  TextNodes t;
  t.min_volume = HUGE_VAL;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream ss(line);
    std::vector<std::string> cols;
    for (std::string c; ss >> c;) cols.push_back(c);
    if (cols.empty()) continue;
    double x = 0, y = 0, z = 0, vol = 0;
    int block = 0;
    std::istringstream row(line);
    if (cols.size() != 5 || !(row >> x >> y >> z >> block >> vol) || !(vol > 0))
      throw InputError(SourceLoc{path.string(), n, 0, ""},
                       "expected five columns 'x y z block volume' (volume > 0): Peridigm's "
                       "text discretization");
    t.x.push_back({x, y, z});
    t.block.push_back(block);
    t.min_volume = std::min(t.min_volume, vol);
  }
  if (t.x.empty()) ctx.fail(at, fmt::format("the node file '{}' has no node", path.string()));
  return t;
}

// Peridigm's Rectangular_Plane bond filter (PdBondFilter::FinitePlane): the rectangle
// r0 + s ub + u ua, 0 <= s <= Bottom_Length, 0 <= u <= Side_Length, ua = ub x n.
void map_bond_filters(const Ctx& ctx, const Param& filters, Built& b) {
  for (const Param& f : ctx.list(filters).children) {
    f.used = true;
    ctx.list(f);
    const std::string type = ctx.text(ctx.require(f, "Type"));
    if (type != "Rectangular_Plane")
      ctx.fail(*f.find("Type"), fmt::format("the bond filter type '{}' has no Peridot equivalent: "
                                            "pre-cracks are rectangles (Rectangular_Plane)",
                                            type));
    auto get3 = [&](const std::string& stem) {
      return Vec3{ctx.number(ctx.require(f, stem + "_X")), ctx.number(ctx.require(f, stem + "_Y")),
                  ctx.number(ctx.require(f, stem + "_Z"))};
    };
    Vec3 n = get3("Normal"), r0 = get3("Lower_Left_Corner"), ub = get3("Bottom_Unit_Vector");
    const double bl = ctx.number(ctx.require(f, "Bottom_Length"));
    const double sl = ctx.number(ctx.require(f, "Side_Length"));
    if (norm(n) == 0 || norm(ub) == 0)
      ctx.fail(f, "the normal and the bottom vector must not be zero");
    n = (1.0 / norm(n)) * n;
    ub = (1.0 / norm(ub)) * ub;
    const Vec3 ua = cross(ub, n);
    ctx.all_read(f);
    YAML::Node rect;
    rect["corner"] = vec(r0.x, r0.y, r0.z);
    rect["edge1"] = vec(bl * ub.x, bl * ub.y, bl * ub.z);
    rect["edge2"] = vec(sl * ua.x, sl * ua.y, sl * ua.z);
    YAML::Node entry;
    entry["rectangle"] = rect;
    b.precracks.push_back(entry);
  }
}

struct Discretization {
  std::string type;
  std::string mesh;                // Exodus, Text File: the path for the Peridot deck
  YAML::Node shape;                // PdQuickGrid
  double spacing = 0;              // PdQuickGrid, Text File
  const Param* horizon = nullptr;  // a horizon for every block (older decks)
};

Discretization map_discretization(Ctx& ctx, const Param& d, Built& b) {
  ctx.list(d);
  Discretization out;
  const Param& type = ctx.require(d, "Type");
  out.type = ctx.text(type);
  b.discretization_type = out.type;
  out.horizon = d.find("Horizon");
  if (const Param* nt = d.find("NeighborhoodType"); nt && ctx.text(*nt) != "Spherical")
    ctx.fail(*nt, "Peridot's families are spherical: only 'Spherical' maps");
  if (const Param* f = d.find("Bond Filters")) map_bond_filters(ctx, *f, b);
  if (const Param* omit = d.find("Omit Bonds Between Blocks")) {
    const std::string v = tidy(ctx.text(*omit));
    if (v == "ALL")
      b.interfaces = YAML::Node(YAML::NodeType::Null);  // filled once the blocks are known
    else if (v != "NONE")
      ctx.fail(*omit, "only 'All' and 'None' map (Peridot's interfaces: bonded: false)");
  }
  if (out.type == "Exodus" || out.type == "Text File") {
    const Param& file = ctx.require(d, "Input Mesh File");
    out.mesh = ctx.path_for_output(ctx.text(file));
    if (out.type == "Text File") {
      const fs::path p = fs::path(ctx.text(file)).is_absolute() ? fs::path(ctx.text(file))
                                                                : ctx.deck_dir / ctx.text(file);
      b.nodes = read_text_nodes(ctx, file, p);
      // The cube root of the smallest volume, to 12 digits (1e-9 m^3 gives 1e-3 m, not 9.99..e-4).
      out.spacing = std::stod(fmt::format("{:.12g}", std::cbrt(b.nodes.min_volume)));
    }
  } else if (out.type == "PdQuickGrid") {
    if (const Param* g = d.find("TensorProduct3DMeshGenerator")) {
      ctx.list(*g);
      if (const Param* t = g->find("Type"); t && ctx.text(*t) != "PdQuickGrid")
        ctx.fail(*t, "expected 'PdQuickGrid'");
      double o[3], len[3];
      int n[3];
      const char* axis[3] = {"X", "Y", "Z"};
      for (int k = 0; k < 3; ++k) {
        o[k] = ctx.number(ctx.require(*g, fmt::format("{} Origin", axis[k])));
        len[k] = ctx.number(ctx.require(*g, fmt::format("{} Length", axis[k])));
        n[k] = ctx.integer(ctx.require(*g, fmt::format("Number Points {}", axis[k])));
        if (len[k] <= 0 || n[k] < 1) ctx.fail(*g, "lengths must be > 0 and point counts >= 1");
      }
      // QuickGrid's points are the centres of n cells of length L/n from the origin: Peridot's
      // lattice of spacing L/n over the box [origin, origin + L], if the cells are cubes.
      out.spacing = std::stod(fmt::format("{:.12g}", len[0] / n[0]));
      for (int k = 1; k < 3; ++k)
        if (std::abs(len[k] / n[k] - out.spacing) > 1e-9 * out.spacing)
          ctx.fail(*g->find(fmt::format("Number Points {}", axis[k])),
                   fmt::format("the cells are {} x {} x {}: Peridot's lattice has cubic cells, so "
                               "X Length / Number Points X must equal the same ratio along Y and Z",
                               len[0] / n[0], len[1] / n[1], len[2] / n[2]));
      YAML::Node box;
      box["min"] = vec(o[0], o[1], o[2]);
      box["max"] = vec(o[0] + len[0], o[1] + len[1], o[2] + len[2]);
      out.shape["box"] = box;
      ctx.all_read(*g);
    } else if (const Param* c = d.find("TensorProductCylinderMeshGenerator")) {
      ctx.list(*c);
      if (const Param* t = c->find("Type"); t && ctx.text(*t) != "PdQuickGrid")
        ctx.fail(*t, "expected 'PdQuickGrid'");
      const double ri = ctx.number(ctx.require(*c, "Inner Radius"));
      const double ro = ctx.number(ctx.require(*c, "Outer Radius"));
      const double len = ctx.number(ctx.require(*c, "Cylinder Length"));
      const int rings = ctx.integer(ctx.require(*c, "Number Points Radius"));
      const double xc = ctx.number(ctx.require(*c, "Ring Center x"));
      const double yc = ctx.number(ctx.require(*c, "Ring Center y"));
      const double z0 = ctx.number(ctx.require(*c, "Z Origin"));
      if (!(ri >= 0 && ro > ri && len > 0 && rings >= 1))
        ctx.fail(*c,
                 "expected 0 <= Inner Radius < Outer Radius, Cylinder Length > 0 and "
                 "Number Points Radius >= 1");
      out.spacing = std::stod(fmt::format("{:.12g}", (ro - ri) / rings));  // 0.005/2: 0.0025
      YAML::Node cyl;
      cyl["base"] = vec(xc, yc, z0);
      cyl["axis"] = vec(0, 0, 1);
      cyl["radius"] = num(ro);
      if (ri > 0) cyl["inner_radius"] = num(ri);
      cyl["length"] = num(len);
      out.shape["cylinder"] = cyl;
      ctx.notes.push_back(fmt::format(
          "{}: QuickGrid fills the tube with rings of polar cells; Peridot fills it with a "
          "cubic lattice of the radial cell size {} (the same tube, volume and horizon; other "
          "node positions)",
          c->path, out.spacing));
      ctx.all_read(*c);
    } else {
      ctx.fail(d,
               "a PdQuickGrid discretization needs a TensorProduct3DMeshGenerator or a "
               "TensorProductCylinderMeshGenerator list");
    }
  } else {
    ctx.fail(type, fmt::format("the discretization type '{}' has no Peridot equivalent (Exodus, "
                               "Text File and PdQuickGrid map)",
                               out.type));
  }
  ctx.all_read(d);
  return out;
}

// ---- materials ----

YAML::Node map_material(const Ctx& ctx, const Param& m) {
  ctx.list(m);
  const Param& model = ctx.require(m, "Material Model");
  const std::string name = ctx.text(model);
  YAML::Node out;
  const std::map<std::string, std::string> models = {
      {"Elastic", "lps"},
      {"Elastic Bond Based", "pmb"},
      {"Elastic Plastic", "elastic_plastic"},
      {"Elastic Plastic Hardening", "elastic_plastic"},
      {"Viscoelastic", "viscoelastic"},
      {"Elastic Correspondence", "correspondence"}};
  const auto it = models.find(name);
  if (it == models.end()) {
    std::string known;
    for (const auto& [k, v] : models) known += (known.empty() ? "'" : ", '") + k + "'";
    ctx.fail(model, fmt::format("the material model '{}' has no Peridot equivalent (these map: "
                                "{})",
                                name, known));
  }
  out["model"] = it->second;
  out["density"] = num(ctx.number(ctx.require(m, "Density")));
  const std::pair<const char*, const char*> moduli[] = {{"Bulk Modulus", "bulk_modulus"},
                                                        {"Shear Modulus", "shear_modulus"},
                                                        {"Young's Modulus", "youngs_modulus"},
                                                        {"Poisson's Ratio", "poissons_ratio"}};
  for (const auto& [pd, key] : moduli)
    if (const Param* p = m.find(pd)) {
      if (name == "Elastic Bond Based" && std::string(pd) != "Bulk Modulus")
        ctx.fail(*p, "Peridigm's Elastic Bond Based takes the bulk modulus alone");
      out[key] = num(ctx.number(*p));
    }
  // Peridigm's Elastic Bond Based reads the bulk modulus, density and horizon alone (its
  // micromodulus 18K/(pi delta^4) with constant influence, no thermal strain): an influence
  // function or thermal expansion given to it does nothing there, so it is refused here rather
  // than mapped to a Peridot material that would use it.
  if (name == "Elastic Bond Based")
    for (const char* ignored : {"Influence Function", "Thermal Expansion Coefficient"})
      if (const Param* p = m.find(ignored))
        ctx.fail(*p,
                 "Peridigm's Elastic Bond Based ignores this parameter (it reads only the "
                 "bulk modulus and density); remove it, or it would change the Peridot model");
  if (const Param* f = m.find("Influence Function")) {
    const std::string v = ctx.text(*f);
    if (v == "Gaussian")
      out["influence_function"] = "gaussian";
    else if (v != "One")  // 'One': Peridot's default, constant influence
      ctx.fail(*f, fmt::format("the influence function '{}' has no Peridot equivalent ('One' "
                               "and 'Gaussian' map)",
                               v));
  }
  if (const Param* a = m.find("Thermal Expansion Coefficient"))
    out["thermal_expansion"] = num(ctx.number(*a));
  if (name == "Elastic Plastic" || name == "Elastic Plastic Hardening")
    out["yield_stress"] = num(ctx.number(ctx.require(m, "Yield Stress")));
  if (name == "Elastic Plastic Hardening")
    out["hardening_modulus"] = num(ctx.number(ctx.require(m, "Hardening Modulus")));
  if (name == "Viscoelastic") {
    out["relaxation_fraction"] = num(ctx.number(ctx.require(m, "lambda_i")));
    out["relaxation_time"] = num(ctx.number(ctx.require(m, "tau b")));
  }
  if (name == "Elastic Correspondence")
    if (const Param* h = m.find("Hourglass Coefficient")) {
      YAML::Node z;
      z["form"] = "peridigm";
      z["coefficient"] = num(ctx.number(*h));
      out["zero_energy_control"] = z;
    }
  ctx.all_read(m);
  return out;
}

YAML::Node map_damage(const Ctx& ctx, const Param& d) {
  ctx.list(d);
  const Param& model = ctx.require(d, "Damage Model");
  if (ctx.text(model) != "Critical Stretch")
    ctx.fail(model, fmt::format("the damage model '{}' has no Peridot equivalent (only 'Critical "
                                "Stretch' maps)",
                                ctx.text(model)));
  YAML::Node f;
  f["critical_stretch"] = num(ctx.number(ctx.require(d, "Critical Stretch")));
  ctx.all_read(d);
  return f;
}

// ---- blocks ----

void map_blocks(Ctx& ctx, const Param& top, const Discretization& disc, Built& b) {
  const Param& blocks = ctx.list(ctx.require(top, "Blocks"));
  const Param* materials = top.find("Materials");
  const Param* damages = top.find("Damage Models");
  if (!materials) ctx.fail(top, "required parameter list 'Materials' is missing");
  ctx.list(*materials);
  // Each Peridigm (material, damage model) pair becomes one Peridot material.
  std::map<std::pair<std::string, std::string>, std::string> made;
  std::set<std::string> taken;
  std::set<int> ids_in_file(b.nodes.block.begin(), b.nodes.block.end()), ids_used;
  b.min_spacing = disc.spacing;
  for (const Param& g : blocks.children) {
    g.used = true;
    ctx.list(g);
    const Param& names = ctx.require(g, "Block Names");
    const Param& mat = ctx.require(g, "Material");
    const Param* dmg = g.find("Damage Model");
    const Param* h = g.find("Horizon");
    if (!h) h = disc.horizon;
    if (!h) ctx.fail(g, "required parameter 'Horizon' is missing (here or in Discretization)");
    if (h->value.find_first_of("xyz") != std::string::npos && !h->is_list)
      ctx.fail(*h, "a horizon that varies in space has no Peridot equivalent: give a number");
    const double horizon = ctx.number(*h);
    const auto key = std::make_pair(ctx.text(mat), dmg ? ctx.text(*dmg) : std::string());
    if (!made.count(key)) {
      const Param* m = materials->find(key.first);
      if (!m) ctx.fail(mat, fmt::format("no material '{}' in Materials", key.first));
      YAML::Node node = map_material(ctx, *m);
      if (dmg) {
        if (!damages) ctx.fail(*dmg, "the deck has no 'Damage Models' list");
        const Param* d = ctx.list(*damages).find(key.second);
        if (!d) ctx.fail(*dmg, fmt::format("no damage model '{}' in Damage Models", key.second));
        node["failure"] = map_damage(ctx, *d);
      }
      std::string name = slug(key.first);
      if (dmg && taken.count(name)) {
        // Two appends, not "_" + slug(...): on that operator+ GCC 12 without -fPIC (a build
        // without Python) reports a false -Wrestrict.
        name += '_';
        name += slug(key.second);
      }
      while (taken.count(name)) name += "_";
      taken.insert(name);
      b.materials[name] = node;
      made[key] = name;
    }
    ctx.all_read(g);
    std::istringstream ss(ctx.text(names));
    for (std::string bn; ss >> bn;) {
      int id = 0;
      if (bn.rfind("block_", 0) != 0 || std::sscanf(bn.c_str() + 6, "%d", &id) != 1 ||
          fmt::format("block_{}", id) != bn)
        ctx.fail(names, fmt::format("'{}' is not a block name of the form block_N", bn));
      if (std::find(b.block_names.begin(), b.block_names.end(), bn) != b.block_names.end())
        ctx.fail(names, fmt::format("'{}' is in two block groups", bn));
      YAML::Node blk;
      blk["name"] = bn;
      blk["material"] = made[key];
      blk["horizon"] = num(horizon);
      if (disc.type == "PdQuickGrid") {
        if (id != 1) ctx.fail(names, "a PdQuickGrid discretization has the one block block_1");
        blk["shape"] = disc.shape;
      } else {
        YAML::Node nodes;
        nodes[disc.type == "Exodus" ? "exodus" : "file"] = disc.mesh;
        nodes["block_id"] = id;
        nodes.SetStyle(YAML::EmitterStyle::Flow);
        blk["nodes"] = nodes;
        if (disc.type == "Text File" && !ids_in_file.count(id))
          ctx.fail(names, fmt::format("the node file has no node of block {}", id));
      }
      if (disc.type == "Exodus")
        b.min_spacing = b.min_spacing > 0 ? std::min(b.min_spacing, horizon / 3) : horizon / 3;
      ids_used.insert(id);
      b.block_names.push_back(bn);
      b.blocks.push_back(blk);
    }
  }
  if (b.block_names.empty()) ctx.fail(blocks, "no block: the list is empty");
  for (int id : ids_in_file)
    if (!ids_used.count(id))
      ctx.fail(blocks, fmt::format("the node file's block {} is in no block group (Peridigm "
                                   "needs a material for every block)",
                                   id));
  for (const Param& m : materials->children) m.used = true;  // unused materials are harmless
  if (damages)
    for (const Param& d : damages->children) d.used = true;
  if (disc.type == "Exodus")
    ctx.notes.push_back(fmt::format(
        "Exodus blocks: discretization.spacing is set to a third of the smallest horizon ({}); "
        "it orders the nodes and does not change the physics",
        b.min_spacing));
}

}  // namespace

Imported import_peridigm(const std::string& deck, const std::string& out) {
  Ctx ctx;
  ctx.file = deck;
  ctx.deck_dir = fs::path(deck).parent_path();
  if (ctx.deck_dir.empty()) ctx.deck_dir = ".";
  ctx.out_dir = fs::path(out).parent_path();
  if (ctx.out_dir.empty()) ctx.out_dir = ".";
  std::ifstream in(deck, std::ios::binary);
  if (!in) throw InputError(SourceLoc{deck, 0, 0, ""}, "cannot read the Peridigm deck");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string ext = fs::path(deck).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const Param top =
      ext == ".xml" ? read_param_xml(ss.str(), deck) : read_param_yaml(ss.str(), deck);

  Built b;
  if (const Param* v = top.find("Verbose")) ctx.boolean(*v);  // console output only
  const Param& d = ctx.require(top, "Discretization");
  const Discretization disc = map_discretization(ctx, d, b);
  map_blocks(ctx, top, disc, b);
  b.discretization["spacing"] = num(b.min_spacing);
  if (b.interfaces.IsNull()) {  // Omit Bonds Between Blocks: All
    b.interfaces = YAML::Node(YAML::NodeType::Sequence);
    for (std::size_t i = 0; i < b.block_names.size(); ++i)
      for (std::size_t j = i + 1; j < b.block_names.size(); ++j) {
        YAML::Node e, pair(YAML::NodeType::Sequence);
        pair.push_back(b.block_names[i]);
        pair.push_back(b.block_names[j]);
        pair.SetStyle(YAML::EmitterStyle::Flow);
        e["blocks"] = pair;
        e["bonded"] = false;
        b.interfaces.push_back(e);
      }
  }
  if (const Param* bcs = top.find("Boundary Conditions")) map_boundary_conditions(ctx, *bcs, b);
  map_solver(ctx, ctx.require(top, "Solver"), b);
  if (const Param* c = top.find("Contact")) map_contact(ctx, *c, b);
  for (const Param& c : top.children)
    if (c.name.rfind("Output", 0) == 0) {
      c.used = true;
      map_output(ctx, c, b);
    }
  for (const Param& c : top.children)
    if (!c.used) {
      const std::map<std::string, std::string> why = {
          {"Compute Class Parameters",
           "Peridot has no compute classes: its history.csv has the energies and, for each node "
           "set, the force and mean displacement"},
          {"Restart", "Peridot's checkpoints are set in output.checkpoint"},
          {"Problem",
           "the pre-1.0 'Problem' layout is not read: use Peridigm's Materials / "
           "Blocks / Discretization layout"}};
      const auto it = why.find(c.name);
      if (it != why.end()) ctx.fail(c, it->second);
    }
  ctx.all_read(top);

  YAML::Emitter e;
  e.SetIndent(2);
  e.SetMapFormat(YAML::Block);
  for (const std::string& n : ctx.notes) e << YAML::Comment("note: " + n) << YAML::Newline;
  YAML::Node root;
  root["title"] = "Imported from the Peridigm deck " + fs::path(deck).filename().string();
  root["discretization"] = b.discretization;
  root["blocks"] = b.blocks;
  root["materials"] = b.materials;
  if (b.precracks.size()) root["precracks"] = b.precracks;
  if (b.interfaces.IsSequence() && b.interfaces.size()) root["interfaces"] = b.interfaces;
  if (b.node_sets.size()) root["node_sets"] = b.node_sets;
  if (b.initial.size()) root["initial_conditions"] = b.initial;
  if (b.boundary.size()) root["boundary_conditions"] = b.boundary;
  if (b.contact.size()) root["contact"] = b.contact;
  root["solver"] = b.solver;
  if (b.output.size()) root["output"] = b.output;
  e << root;
  Imported result;
  result.yaml =
      std::string("# Written by `peridot import peridigm ") + deck + "`.\n" + e.c_str() + "\n";
  result.notes = ctx.notes;
  return result;
}

}  // namespace peridot::peridigm
