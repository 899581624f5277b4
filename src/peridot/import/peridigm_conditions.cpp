// The Peridigm deck's conditions, solver, contact and output as Peridot's sections: node sets
// (node lists and files of a text discretization become boxes, checked to select exactly the
// same nodes; Exodus node sets stay the mesh's), initial and boundary conditions with their
// expressions, Verlet and QuasiStatic, the short-range contact force, the output variables.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "peridot/import/peridigm_internal.hpp"

namespace peridot::peridigm {

namespace fs = std::filesystem;

namespace {

YAML::Node flow3(const std::vector<std::string>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (const auto& s : v) n.push_back(s);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

// Peridigm's node ids (1-based) of a node set: a list of numbers, or a file of them.
std::vector<long> node_ids(const Ctx& ctx, const Param& p) {
  const std::string& v = ctx.text(p);
  std::istringstream probe(v);
  std::vector<long> ids;
  std::string tok;
  bool numbers = true;
  while (probe >> tok) {
    char* end = nullptr;
    const long id = std::strtol(tok.c_str(), &end, 10);
    if (!end || *end) {
      numbers = false;
      break;
    }
    ids.push_back(id);
  }
  if (!numbers) {
    ids.clear();
    const fs::path path = fs::path(v).is_absolute() ? fs::path(v) : ctx.deck_dir / v;
    std::ifstream in(path);
    if (!in) ctx.fail(p, fmt::format("cannot read the node set file '{}'", path.string()));
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      const auto first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#' || line[first] == '/' ||
          line[first] == '*')
        continue;
      std::istringstream ss(line);
      for (std::string t; ss >> t;) {
        char* end = nullptr;
        const long id = std::strtol(t.c_str(), &end, 10);
        if (!end || *end)
          throw InputError(SourceLoc{path.string(), n, 0, ""},
                           fmt::format("expected node numbers, got '{}'", t));
        ids.push_back(id);
      }
    }
  }
  if (ids.empty()) ctx.fail(p, "the node set has no node");
  return ids;
}

// A node set of a text discretization as a Peridot box: the box around its nodes, grown by a
// quarter of the spacing, must hold those nodes and no other, or the set is refused.
YAML::Node box_node_set(const Ctx& ctx, const Param& p, const Built& b) {
  const TextNodes& t = b.nodes;
  std::vector<long> ids = node_ids(ctx, p);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (long id : ids) {
    if (id < 1 || id > static_cast<long>(t.x.size()))
      ctx.fail(p, fmt::format("node {} is not in the node file (it has {} nodes, numbered from 1)",
                              id, t.x.size()));
    lo = min(lo, t.x[id - 1]);
    hi = max(hi, t.x[id - 1]);
  }
  const double h = std::cbrt(t.min_volume), margin = 0.25 * h, tol = 1e-5 * h;
  long inside = 0;
  for (const Vec3& x : t.x) {
    bool in = true;
    for (int k = 0; k < 3; ++k)
      in = in && x[k] >= lo[k] - margin - tol && x[k] <= hi[k] + margin + tol;
    inside += in;
  }
  if (inside != static_cast<long>(ids.size()))
    ctx.fail(p, fmt::format("the node set's {} nodes are not all the nodes of the box around "
                            "them ({} are): Peridot's node sets are regions, and this one is not "
                            "a box",
                            ids.size(), inside));
  auto v = [](Vec3 a) {
    return flow3({fmt::format("{}", a.x), fmt::format("{}", a.y), fmt::format("{}", a.z)});
  };
  YAML::Node box;
  box["min"] = v(lo - Vec3{margin, margin, margin});
  box["max"] = v(hi + Vec3{margin, margin, margin});
  YAML::Node set;
  set["box"] = box;
  return set;
}

struct InitialGroup {
  std::string type, set;  // "velocity" / "displacement", the Peridot node set
  std::vector<std::string> c = {"", "", ""};
  const Param* at = nullptr;
};

}  // namespace

void map_boundary_conditions(Ctx& ctx, const Param& bcs, Built& b) {
  ctx.list(bcs);
  std::map<std::string, std::string> sets;  // tidy Peridigm name -> Peridot name
  std::set<std::string> taken(b.block_names.begin(), b.block_names.end());
  auto new_name = [&](const std::string& peridigm) {
    std::string n = slug(peridigm);
    while (taken.count(n)) n += "_";
    taken.insert(n);
    return n;
  };
  for (const Param& c : bcs.children) {
    if (c.is_list || tidy(c.name).find("NODE_SET") == std::string::npos) continue;
    c.used = true;
    if (b.discretization_type != "Text File")
      ctx.fail(c, fmt::format("a node set given as node numbers maps only for a Text File "
                              "discretization (this one is {}): Peridot's node sets are regions"
                              "{}",
                              b.discretization_type,
                              b.discretization_type == "Exodus" ? ", and an Exodus mesh's own node "
                                                                  "sets are used by name"
                                                                : ""));
    const std::string name = new_name(c.name);
    b.node_sets[name] = box_node_set(ctx, c, b);
    sets[tidy(c.name)] = name;
  }
  auto resolve = [&](const Param& p) {
    const std::string t = tidy(ctx.text(p));
    if (t == "FULL_DOMAIN") {
      const YAML::Node& sets_now = b.node_sets;
      if (!sets_now["full_domain"]) b.node_sets["full_domain"] = YAML::Node(YAML::NodeType::Map);
      return std::string("full_domain");
    }
    if (t == "ALL_SETS")
      ctx.fail(p,
               "'All Sets' (every node set at once) has no Peridot equivalent: give one "
               "condition per node set");
    if (sets.count(t)) return sets[t];
    if (b.discretization_type != "Exodus")
      ctx.fail(p, fmt::format("no node set '{}' is defined in Boundary Conditions", p.value));
    const std::string name = new_name(ctx.text(p));
    YAML::Node s;
    s["mesh_set"] = ctx.text(p);
    b.node_sets[name] = s;
    sets[t] = name;
    return name;
  };
  std::vector<InitialGroup> groups;
  std::set<std::string> body_forces;
  for (const Param& c : bcs.children) {
    if (!c.is_list) continue;
    c.used = true;
    const Param& type = ctx.require(c, "Type");
    const std::string t = tidy(ctx.text(type));
    const Param& set = ctx.require(c, "Node Set");
    const Param* coord = c.find("Coordinate");
    int k = 0;
    if (coord) {
      const std::string x = tidy(ctx.text(*coord));
      if (x != "X" && x != "Y" && x != "Z") ctx.fail(*coord, "expected x, y or z");
      k = x[0] - 'X';
    }
    const std::string value = expression(ctx, ctx.require(c, "Value"));
    const std::string axis(1, static_cast<char>('x' + k));
    if (t == "INITIAL_VELOCITY" || t == "INITIAL_DISPLACEMENT") {
      const std::string kind = t == "INITIAL_VELOCITY" ? "velocity" : "displacement";
      const std::string s = resolve(set);
      auto g = std::find_if(groups.begin(), groups.end(),
                            [&](const InitialGroup& x) { return x.type == kind && x.set == s; });
      if (g == groups.end()) {
        groups.push_back({kind, s, {"", "", ""}, &c});
        g = groups.end() - 1;
      }
      g->c[k] = value;
      ctx.all_read(c);
      continue;
    }
    YAML::Node e;
    e["node_set"] = resolve(set);
    YAML::Node comp;
    comp[axis] = value;
    comp.SetStyle(YAML::EmitterStyle::Flow);
    if (t == "PRESCRIBED_DISPLACEMENT") {
      e["displacement"] = comp;
    } else if (t == "BODY_FORCE") {
      // Peridigm sets a body force (a later one on the same node and axis replaces it), Peridot
      // adds them: two on one set and axis would differ.
      if (!body_forces.insert(e["node_set"].as<std::string>() + axis).second)
        ctx.fail(c,
                 "a second Body Force on this node set and coordinate: Peridigm keeps the "
                 "last, Peridot would add them; give one");
      e["body_force"] = comp;
    } else {
      ctx.fail(type, fmt::format("the condition type '{}' has no Peridot equivalent (Prescribed "
                                 "Displacement, Initial Velocity, Initial Displacement and Body "
                                 "Force map)",
                                 ctx.text(type)));
    }
    ctx.all_read(c);
    b.boundary.push_back(e);
  }
  // Peridigm sets initial values one component at a time; Peridot's entries give all three, so
  // a component left out is 0, which overwrites another entry's on shared nodes.
  for (const InitialGroup& g : groups) {
    const bool partial = std::count(g.c.begin(), g.c.end(), std::string()) > 0;
    const long same = std::count_if(groups.begin(), groups.end(),
                                    [&](const InitialGroup& x) { return x.type == g.type; });
    if (partial && same > 1)
      ctx.fail(*g.at, fmt::format("initial {}s on several node sets, one of them with a component "
                                  "left out: Peridot's initial conditions give all three, which "
                                  "could overwrite another set's on shared nodes; give x, y and z "
                                  "on each set",
                                  g.type));
    std::vector<std::string> v;
    for (const std::string& s : g.c) v.push_back(s.empty() ? "0" : s);
    YAML::Node e;
    e["node_set"] = g.set;
    e[g.type] = flow3(v);
    b.initial.push_back(e);
  }
  ctx.all_read(bcs);
}

void map_solver(Ctx& ctx, const Param& solver, Built& b) {
  ctx.list(solver);
  if (const Param* v = solver.find("Verbose")) ctx.boolean(*v);
  if (const Param* t0 = solver.find("Initial Time"); t0 && ctx.number(*t0) != 0)
    ctx.fail(*t0, "Peridot's runs start at t = 0: shift the deck's times");
  const Param& tf = ctx.require(solver, "Final Time");
  const double final_time = ctx.number(tf);
  const Param* verlet = solver.find("Verlet");
  const Param* qs = solver.find("QuasiStatic");
  for (const char* n : {"Implicit", "NOXQuasiStatic", "ImplicitDiffusion"})
    if (const Param* p = solver.find(n))
      ctx.fail(*p, std::string(n) == "Implicit"
                       ? "Peridot has no implicit dynamics (Newmark): use Verlet, or QuasiStatic "
                         "for equilibrium"
                       : "this solver has no Peridot equivalent (Verlet and QuasiStatic map)");
  if (verlet && qs) ctx.fail(*qs, "a deck has one solver: Verlet or QuasiStatic");
  if (verlet) {
    ctx.list(*verlet);
    b.solver["type"] = "explicit";
    b.solver["final_time"] = num(final_time);
    const Param* sf = verlet->find("Safety Factor");
    const Param* dt = verlet->find("Fixed dt");
    if (sf && dt) ctx.fail(*dt, "give 'Safety Factor' or 'Fixed dt', not both");
    if (sf) b.solver["safety_factor"] = num(ctx.number(*sf));
    if (dt) b.solver["time_step"] = num(ctx.number(*dt));
    if (!sf && !dt)
      ctx.notes.push_back(verlet->path +
                          " gives neither 'Safety Factor' nor 'Fixed dt': the time "
                          "step is Peridot's default, 0.8 x its stable time step");
    ctx.all_read(*verlet);
  } else if (qs) {
    ctx.list(*qs);
    b.solver["type"] = "quasi_static";
    b.solver["final_time"] = num(final_time);
    b.solver["steps"] = ctx.integer(ctx.require(*qs, "Number of Load Steps"));
    b.solver["method"] = "newton";  // Peridigm's QuasiStatic: Newton with the tangent
    if (const Param* it = qs->find("Maximum Solver Iterations"))
      b.solver["max_iterations"] = ctx.integer(*it);
    if (const Param* rt = qs->find("Relative Tolerance"))
      b.solver["tolerance"] = num(ctx.number(*rt));
    if (const Param* at = qs->find("Absolute Tolerance"))
      ctx.fail(*at,
               "Peridot's tolerance is relative (the residual over the reaction forces); "
               "an absolute residual has no equivalent: give 'Relative Tolerance'");
    ctx.all_read(*qs);
  } else {
    for (const Param& c : solver.children)
      if (c.is_list && !c.used)
        ctx.fail(c, fmt::format("the solver '{}' has no Peridot equivalent (Verlet and "
                                "QuasiStatic map)",
                                c.name));
    ctx.fail(solver, "no solver: give Verlet or QuasiStatic");
  }
  ctx.all_read(solver);
}

void map_contact(Ctx& ctx, const Param& contact, Built& b) {
  ctx.list(contact);
  auto& c = b.contact;
  c["form"] = "peridigm";
  if (const Param* v = contact.find("Verbose")) ctx.boolean(*v);
  if (const Param* r = contact.find("Search Radius")) c["search_radius"] = num(ctx.number(*r));
  if (const Param* f = contact.find("Search Frequency")) c["search_every"] = ctx.integer(*f);
  std::map<std::string, double> friction;  // model -> coefficient
  double radius = -1, spring = -1;
  const Param* first_model = nullptr;
  auto read_model = [&](const Param& m) {
    ctx.list(m);
    if (const Param* t = m.find("Contact Model"); t && ctx.text(*t) != "Short Range Force")
      ctx.fail(*t, "only the 'Short Range Force' contact model maps");
    const double r = ctx.number(ctx.require(m, "Contact Radius"));
    const double k = ctx.number(ctx.require(m, "Spring Constant"));
    if (first_model && (r != radius || k != spring))
      ctx.fail(m, fmt::format("Peridot's contact has one radius and spring constant for every "
                              "pair; {} gives others",
                              first_model->path));
    if (!first_model) first_model = &m;
    radius = r;
    spring = k;
    if (const Param* mu = m.find("Friction Coefficient")) friction[m.name] = ctx.number(*mu);
    if (const Param* h = m.find("Horizon")) c["horizon"] = num(ctx.number(*h));
    ctx.all_read(m);
  };
  YAML::Node pairs(YAML::NodeType::Sequence);
  if (const Param* models = contact.find("Models")) {
    for (const Param& m : ctx.list(*models).children) {
      m.used = true;
      read_model(m);
    }
    const Param& inter = ctx.list(ctx.require(contact, "Interactions"));
    for (const Param& i : inter.children) {
      i.used = true;
      ctx.list(i);
      const std::string a = ctx.text(ctx.require(i, "First Block"));
      const std::string bb = ctx.text(ctx.require(i, "Second Block"));
      const Param& model = ctx.require(i, "Contact Model");
      if (!models->find(ctx.text(model)))
        ctx.fail(model, fmt::format("no contact model '{}' in Models", ctx.text(model)));
      for (const std::string& n : {a, bb})
        if (std::find(b.block_names.begin(), b.block_names.end(), n) == b.block_names.end())
          ctx.fail(i, fmt::format("no block '{}' in Blocks", n));
      YAML::Node pair;
      pair["blocks"] = flow3({a, bb});
      if (friction.count(ctx.text(model))) pair["friction"] = num(friction[ctx.text(model)]);
      pair.SetStyle(YAML::EmitterStyle::Flow);
      pairs.push_back(pair);
      ctx.all_read(i);
    }
    models->used = true;
  } else if (const Param* srf = contact.find("Short Range Force")) {
    read_model(*srf);  // the older layout: every pair of blocks
    if (friction.count(srf->name)) c["friction"] = num(friction[srf->name]);
  } else {
    ctx.fail(contact, "expected a 'Models' list (with 'Interactions') or 'Short Range Force'");
  }
  c["radius"] = num(radius);
  c["spring_constant"] = num(spring);
  if (pairs.size()) c["pairs"] = pairs;
  ctx.all_read(contact);
}

void map_output(Ctx& ctx, const Param& out, Built& b) {
  ctx.list(out);
  // Peridigm writes ExodusII (its only type, and its default): so does the imported deck (as
  // fields.e, or fields.e.NP.RANK a rank), with the VTU frames ParaView and `peridot post` read.
  if (const Param* t = out.find("Output File Type"))
    if (ctx.text(*t) != "ExodusII") ctx.fail(*t, "expected ExodusII");
  YAML::Node format;
  format.push_back("vtu");
  format.push_back("exodus");
  format.SetStyle(YAML::EmitterStyle::Flow);
  b.output["format"] = format;
  ctx.notes.push_back(out.path +
                      ": Peridot writes the Exodus file as fields.e (fields.e.NP.RANK under "
                      "mpirun) in the output folder, next to VTU frames (fields/*.vtu) and "
                      "history.csv");
  if (const Param* f = out.find("Output Format")) ctx.text(*f);      // binary or ASCII Exodus
  if (const Param* p = out.find("Parallel Write")) ctx.boolean(*p);  // one file per rank or not
  if (const Param* n = out.find("Output Filename")) b.output["directory"] = ctx.text(*n);
  const int every = out.find("Output Frequency") ? ctx.integer(*out.find("Output Frequency")) : 1;
  if (every < 1) ctx.fail(*out.find("Output Frequency"), "expected a number of steps >= 1");
  std::set<std::string> models;
  for (const auto& m : b.materials) models.insert(m.second["model"].as<std::string>());
  const bool stress = models.count("elastic_plastic") || models.count("viscoelastic") ||
                      models.count("correspondence");
  const std::set<std::string> fields = {
      "Displacement", "Velocity", "Force_Density",     "Damage",     "Volume", "Element_Id",
      "ID",           "Block_Id", "Model_Coordinates", "Coordinates"};
  const std::set<std::string> state = {"Dilatation", "Weighted_Volume"};
  const std::set<std::string> globals = {"Global_Kinetic_Energy", "Global_Strain_Energy"};
  bool any_field = false, any_global = false;
  if (const Param* vars = out.find("Output Variables")) {
    for (const Param& v : ctx.list(*vars).children) {
      v.used = true;
      if (!ctx.boolean(v)) continue;
      if (fields.count(v.name) || (state.count(v.name) && (models.count("lps") || stress)) ||
          ((v.name == "Cauchy_Stress") && stress) ||
          (v.name == "Von_Mises_Stress" && models.count("correspondence")) ||
          (v.name == "Equivalent_Plastic_Strain" && models.count("elastic_plastic")))
        any_field = true;
      else if (globals.count(v.name))
        any_global = true;
      else
        ctx.fail(v, fmt::format("Peridot writes no '{}' for this deck (its frames hold "
                                "displacement, velocity, force density, damage, volume, block, "
                                "id and the models' own fields; history.csv the energies): set "
                                "it false or remove it",
                                v.name));
    }
  }
  auto lower = [&](const char* section) {
    YAML::Node s = b.output[section];
    if (!s || s["every"].as<int>() > every) {
      YAML::Node n;
      n["every"] = every;
      n.SetStyle(YAML::EmitterStyle::Flow);
      b.output[section] = n;
    }
  };
  if (any_field || !any_global) lower("fields");
  if (any_global) lower("history");
  ctx.all_read(out);
}

}  // namespace peridot::peridigm
