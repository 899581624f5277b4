#include "peridot/geometry/mesh.hpp"
#include "peridot/geometry/mesh_data.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <unordered_map>
#include <unordered_set>

#ifdef PERIDOT_HAVE_GMSH
#include <dlfcn.h>
#endif

namespace peridot::geometry {

namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

bool same_name(const Mesh& mesh, const std::string& a, const std::string& b) {
  return mesh.case_insensitive ? upper(a) == upper(b) : a == b;
}

std::string join(const std::vector<std::string>& names) {
  if (names.empty()) return "(none)";
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// The names of the sets that hold solid elements (those a block can take).
std::vector<std::string> solid_set_names(const Mesh& mesh,
                                         const std::unordered_set<std::int64_t>& solid_ids) {
  std::vector<std::string> out;
  for (const Set& s : mesh.sets)
    if (std::any_of(s.elements.begin(), s.elements.end(),
                    [&](std::int64_t e) { return solid_ids.count(e) > 0; }) &&
        std::find(out.begin(), out.end(), s.name) == out.end())
      out.push_back(s.name);
  return out;
}

// The size of an element for the degeneracy test: its nodes' bounding-box diagonal.
template <std::size_t N>
double element_size(const Vec3 (&p)[N]) {
  Vec3 lo = p[0], hi = p[0];
  for (const Vec3& q : p)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], q[d]);
      hi[d] = std::max(hi[d], q[d]);
    }
  return norm(hi - lo);
}

}  // namespace

MeshNodes finish(const Mesh& mesh, const std::string& path, const std::string& group,
                 const std::vector<std::string>& sets, const SourceLoc& mesh_loc,
                 const SourceLoc& group_loc) {
  std::unordered_map<std::int64_t, std::size_t> solid_at;
  std::unordered_set<std::int64_t> solid_ids;
  for (std::size_t s = 0; s < mesh.solids.size(); ++s) {
    solid_at.emplace(mesh.solids[s].id, s);
    solid_ids.insert(mesh.solids[s].id);
  }
  auto at_line = [&](int line) {
    return line > 0 ? SourceLoc{path, line, 1, mesh_loc.key} : mesh_loc;
  };
  auto in_file = [&](int line) { return line > 0 ? std::string() : fmt::format(" of '{}'", path); };

  // 1. The block's elements: the group's solids, or every solid.
  std::vector<bool> take(mesh.solids.size(), group.empty());
  if (!group.empty()) {
    const std::vector<std::string> choices = solid_set_names(mesh, solid_ids);
    bool found = false;
    for (const Set& s : mesh.sets)
      if (same_name(mesh, s.name, group)) {
        found = true;
        for (std::int64_t e : s.elements)
          if (auto it = solid_at.find(e); it != solid_at.end()) take[it->second] = true;
      }
    if (!found)
      throw InputError(group_loc,
                       fmt::format("'{}' has no {} named '{}'; its {}s of solid elements: {}", path,
                                   mesh.set_word, group, mesh.set_word, join(choices)));
    if (std::find(take.begin(), take.end(), true) == take.end())
      throw InputError(
          group_loc, fmt::format("the {} '{}' of '{}' holds no solid element (a set of faces or "
                                 "nodes serves as a node set: node_sets: {{NAME: {{mesh_set: "
                                 "{}}}}}); its {}s of solid elements: {}",
                                 mesh.set_word, group, path, group, mesh.set_word, join(choices)));
  }
  std::size_t taken = 0;
  for (std::size_t s = 0; s < mesh.solids.size(); ++s) {
    if (!take[s]) continue;
    const Solid& e = mesh.solids[s];
    if (e.nodes_per == 0) {
      std::size_t count = 0;
      for (std::size_t t = 0; t < mesh.solids.size(); ++t)
        count += take[t] && mesh.solids[t].type == e.type;
      throw InputError(at_line(e.line),
                       fmt::format("element {}{} is of type '{}' ({} such in the block): only "
                                   "linear solids are read, 4-node tetrahedra and 8-node "
                                   "hexahedra (quadratic elements, prisms and pyramids are not)",
                                   e.id, in_file(e.line), e.type, count));
    }
    ++taken;
  }
  if (taken == 0) {
    std::vector<std::string> had;
    for (const auto& [type, count] : mesh.other_types)
      had.push_back(fmt::format("{} of type '{}'", count, type));
    throw InputError(mesh_loc, fmt::format("'{}' has no solid element (4-node tetrahedra, 8-node "
                                           "hexahedra) to make nodes of; its elements: {}",
                                           path, join(had)));
  }

  // 2. One node per element: its centroid and volume.
  MeshNodes out;
  std::unordered_map<std::int64_t, std::uint32_t> node_of;  // element id -> cloud index
  for (std::size_t s = 0; s < mesh.solids.size(); ++s) {
    if (!take[s]) continue;
    const Solid& e = mesh.solids[s];
    Vec3 p[8];
    for (int k = 0; k < e.nodes_per; ++k) {
      const auto it = mesh.nodes.find(e.node[static_cast<std::size_t>(k)]);
      if (it == mesh.nodes.end())
        throw InputError(at_line(e.line),
                         fmt::format("element {}{} names node {}, which is not defined", e.id,
                                     in_file(e.line), e.node[static_cast<std::size_t>(k)]));
      p[k] = it->second;
    }
    ElementGeometry g;
    double size;
    if (e.nodes_per == 1) {  // an Exodus sphere element: its node, its own volume
      g = {e.volume, p[0]};
      size = 0;
    } else if (e.nodes_per == 4) {
      const Vec3 t[4] = {p[0], p[1], p[2], p[3]};
      g = tet_geometry(t);
      size = element_size(t);
    } else {
      g = hex_geometry(p);
      size = element_size(p);
    }
    if (!(g.volume > 1e-12 * size * size * size) || !std::isfinite(g.volume))
      throw InputError(
          at_line(e.line),
          fmt::format("element {}{} ({}) is degenerate: its volume is {:.6g} (its size {:.4g}); "
                      "{}",
                      e.id, in_file(e.line), e.type, g.volume, size,
                      e.nodes_per == 1 ? "a sphere element's volume attribute must be positive"
                      : g.volume < 0   ? "a negative volume is an element whose nodes are in "
                                         "the wrong order (inverted)"
                                       : "its nodes are coplanar or coincide"));
    node_of.emplace(e.id, static_cast<std::uint32_t>(out.cloud.position.size()));
    out.cloud.position.push_back(g.centroid);
    out.cloud.volume.push_back(g.volume);
    out.element.push_back(e.id);
    if (e.line > 0) out.cloud.line.push_back(e.line);
  }

  // 3. The node sets asked for: a set's own elements, and the elements touching its nodes.
  for (const Set& s : mesh.sets)
    if (std::find(out.set_names.begin(), out.set_names.end(), s.name) == out.set_names.end())
      out.set_names.push_back(s.name);
  for (const std::string& name : sets) {
    bool found = false;
    std::unordered_set<std::int64_t> nodes;
    std::vector<std::uint32_t> selected;
    for (const Set& s : mesh.sets) {
      if (!same_name(mesh, s.name, name)) continue;
      found = true;
      nodes.insert(s.nodes.begin(), s.nodes.end());
      for (std::int64_t e : s.elements) {
        if (auto it = node_of.find(e); it != node_of.end()) selected.push_back(it->second);
        if (auto it = mesh.others.find(e); it != mesh.others.end())
          nodes.insert(it->second.begin(), it->second.end());
      }
    }
    if (!nodes.empty())
      for (std::size_t s = 0; s < mesh.solids.size(); ++s) {
        if (!take[s]) continue;
        const Solid& e = mesh.solids[s];
        for (int k = 0; k < e.nodes_per; ++k)
          if (nodes.count(e.node[static_cast<std::size_t>(k)])) {
            selected.push_back(node_of.at(e.id));
            break;
          }
      }
    std::sort(selected.begin(), selected.end());
    selected.erase(std::unique(selected.begin(), selected.end()), selected.end());
    out.set_found.push_back(found);
    out.set_nodes.push_back(std::move(selected));
  }
  return out;
}

namespace {

// ---- Abaqus .inp ----

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (true) {
    const std::size_t comma = line.find(',', from);
    out.push_back(trim(std::string_view(line).substr(from, comma - from)));
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  if (out.size() > 1 && out.back().empty()) out.pop_back();  // a trailing comma
  return out;
}

bool parse_int(const std::string& s, std::int64_t& v) {
  const char* b = s.data() + (s.size() > 1 && s[0] == '+');
  const auto [end, ec] = std::from_chars(b, s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size();
}

bool parse_real(const std::string& s, double& v) {
  const char* b = s.data() + (s.size() > 1 && s[0] == '+');
  const auto [end, ec] = std::from_chars(b, s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(v);
}

// The linear solid types read, and their node counts; other C3D* types are solids not read.
int abaqus_nodes(const std::string& type) {
  static const std::map<std::string, int> kRead = {{"C3D4", 4},  {"C3D4H", 4}, {"C3D8", 8},
                                                   {"C3D8R", 8}, {"C3D8H", 8}, {"C3D8I", 8},
                                                   {"C3D8RH", 8}};
  const auto it = kRead.find(type);
  return it == kRead.end() ? 0 : it->second;
}

class InpReader {
 public:
  InpReader(const std::string& path, const SourceLoc& mesh_loc) : path_(path), key_(mesh_loc.key) {
    mesh_.case_insensitive = true;
    mesh_.set_word = "element or node set";
  }

  Mesh read() {
    std::ifstream in(path_);
    if (!in) throw InputError(SourceLoc{path_, 0, 0, key_}, "cannot open the mesh file");
    for (std::string text; std::getline(in, text);) {
      if (!text.empty() && text.back() == '\r') text.pop_back();
      lines_.push_back(std::move(text));
    }
    std::size_t i = 0;
    while (i < lines_.size()) {
      const std::string t = trim(lines_[i]);
      if (t.empty() || t.rfind("**", 0) == 0) {
        ++i;
        continue;
      }
      if (t[0] != '*')
        fail(i, fmt::format("a data line before any keyword: '{}' (keywords start with '*')",
                            t.substr(0, 40)));
      i = keyword(i);
    }
    resolve_element_sets();
    return std::move(mesh_);
  }

 private:
  [[noreturn]] void fail(std::size_t i, const std::string& message) const {
    throw InputError(SourceLoc{path_, static_cast<int>(i + 1), 1, key_}, message);
  }

  // The data lines after keyword line i: up to the next keyword, comments skipped.
  std::size_t data_end(std::size_t i) const {
    std::size_t j = i + 1;
    while (j < lines_.size()) {
      const std::string t = trim(lines_[j]);
      if (!t.empty() && t[0] == '*' && t.rfind("**", 0) != 0) break;
      ++j;
    }
    return j;
  }
  bool is_data(std::size_t j) const {
    const std::string t = trim(lines_[j]);
    return !t.empty() && t.rfind("**", 0) != 0;
  }

  // Reads keyword line i and its data; returns the line after them.
  std::size_t keyword(std::size_t i) {
    std::vector<std::string> parts = split_commas(trim(lines_[i]).substr(1));
    std::string name;
    for (char c : parts[0])
      if (!std::isspace(static_cast<unsigned char>(c)))
        name += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    std::map<std::string, std::string> params;
    for (std::size_t k = 1; k < parts.size(); ++k) {
      if (parts[k].empty()) continue;
      const std::size_t eq = parts[k].find('=');
      std::string key = upper(trim(parts[k].substr(0, eq)));
      std::string value = eq == std::string::npos ? "" : trim(parts[k].substr(eq + 1));
      if (value.size() >= 2 && value.front() == '"' && value.back() == '"')
        value = value.substr(1, value.size() - 2);
      params[key] = value;
    }
    const std::size_t end = data_end(i);
    static const std::vector<std::string> kRefused = {
        "PART",    "ENDPART",   "ASSEMBLY", "ENDASSEMBLY", "INSTANCE",      "ENDINSTANCE",
        "INCLUDE", "NGEN",      "NCOPY",    "NFILL",       "NMAP",          "ELGEN",
        "ELCOPY",  "TRANSFORM", "SYSTEM",   "PARAMETER",   "NODALTHICKNESS"};
    if (std::find(kRefused.begin(), kRefused.end(), name) != kRefused.end())
      fail(i, fmt::format("*{} is not read: Peridot reads a flat input file of *NODE, *ELEMENT, "
                          "*ELSET and *NSET (in Abaqus/CAE, the model's attribute 'Do not use "
                          "parts and assemblies in input files' writes one)",
                          parts[0]));
    auto only = [&](const std::vector<std::string>& allowed) {
      for (const auto& [k, v] : params)
        if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
          fail(i, fmt::format("*{}: the parameter '{}' is not read (this reader takes {})",
                              parts[0], k, join(allowed)));
    };
    if (name == "NODE") {
      only({"NSET"});
      nodes(i, end, params.count("NSET") ? set_named(params["NSET"], i) : kNoSet);
    } else if (name == "ELEMENT") {
      only({"TYPE", "ELSET"});
      if (!params.count("TYPE") || params["TYPE"].empty())
        fail(i, "*ELEMENT needs TYPE= (e.g. TYPE=C3D8)");
      elements(i, end, upper(params["TYPE"]),
               params.count("ELSET") ? set_named(params["ELSET"], i) : kNoSet);
    } else if (name == "ELSET" || name == "NSET") {
      only({name, "GENERATE", "INTERNAL"});
      if (!params.count(name) || params[name].empty())
        fail(i, fmt::format("*{} needs {}=NAME", name, name));
      set_members(i, end, name == "ELSET", set_named(params[name], i), params.count("GENERATE"));
    }
    // Other keywords (materials, sections, steps, loads) say nothing of the geometry.
    return end;
  }

  // The index of the set of that name, a new one if there is none (Abaqus adds the members
  // of a set given twice).
  std::size_t set_named(const std::string& name, std::size_t i) {
    if (name.empty()) fail(i, "a set needs a name");
    for (std::size_t s = 0; s < mesh_.sets.size(); ++s)
      if (upper(mesh_.sets[s].name) == upper(name)) return s;
    mesh_.sets.push_back(Set{name, {}, {}});
    element_lines_.emplace_back();
    return mesh_.sets.size() - 1;
  }

  static constexpr std::size_t kNoSet = ~std::size_t{0};

  void nodes(std::size_t i, std::size_t end, std::size_t set) {
    for (std::size_t j = i + 1; j < end; ++j) {
      if (!is_data(j)) continue;
      const std::vector<std::string> v = split_commas(lines_[j]);
      if (v.size() < 3 || v.size() > 4)
        fail(j, fmt::format("*NODE: expected 'number, x, y, z' (or 'number, x, y'), got {} "
                            "entries",
                            v.size()));
      std::int64_t id;
      if (!parse_int(v[0], id) || id <= 0)
        fail(j, fmt::format("*NODE: '{}' is not a node number (a positive integer)", v[0]));
      Vec3 p{0, 0, 0};
      for (std::size_t d = 1; d < v.size(); ++d)
        if (!parse_real(v[d], p[static_cast<int>(d - 1)]))
          fail(j, fmt::format("*NODE: coordinate {} '{}' is not a finite number", d, v[d]));
      if (!mesh_.nodes.emplace(id, p).second) fail(j, fmt::format("node {} is defined twice", id));
      if (set != kNoSet) mesh_.sets[set].nodes.push_back(id);
    }
  }

  void elements(std::size_t i, std::size_t end, const std::string& type, std::size_t set) {
    const int per = abaqus_nodes(type);
    const bool solid = per > 0 || type.rfind("C3D", 0) == 0;
    for (std::size_t j = i + 1; j < end; ++j) {
      if (!is_data(j)) continue;
      // A line that ends with a comma continues on the next.
      const std::size_t first = j;
      std::string text = trim(lines_[j]);
      while (!text.empty() && text.back() == ',' && j + 1 < end) text += trim(lines_[++j]);
      const std::vector<std::string> v = split_commas(text);
      std::vector<std::int64_t> ids(v.size());
      for (std::size_t k = 0; k < v.size(); ++k)
        if (!parse_int(v[k], ids[k]) || ids[k] <= 0)
          fail(first, fmt::format("*ELEMENT: '{}' is not {} (a positive integer)", v[k],
                                  k == 0 ? "an element number" : "a node number"));
      if (per > 0 && ids.size() != static_cast<std::size_t>(per) + 1)
        fail(first, fmt::format("*ELEMENT, TYPE={}: expected the element number and {} node "
                                "numbers, got {} numbers",
                                type, per, ids.size()));
      if (ids.size() < 2) fail(first, "*ELEMENT: expected the element number and its nodes");
      if (!element_ids_.insert(ids[0]).second)
        fail(first, fmt::format("element {} is defined twice", ids[0]));
      if (solid) {
        Solid e;
        e.id = ids[0];
        e.nodes_per = per;
        e.type = type;
        e.line = static_cast<int>(first + 1);
        for (int k = 0; k < per; ++k) e.node[static_cast<std::size_t>(k)] = ids[k + 1];
        mesh_.solids.push_back(e);
      } else {
        mesh_.others.emplace(ids[0], std::vector<std::int64_t>(ids.begin() + 1, ids.end()));
        ++mesh_.other_types[type];
      }
      if (set != kNoSet) {
        mesh_.sets[set].elements.push_back(ids[0]);
        element_lines_[set].push_back(static_cast<int>(first + 1));
      }
    }
  }

  void set_members(std::size_t i, std::size_t end, bool elements, std::size_t index,
                   bool generate) {
    for (std::size_t j = i + 1; j < end; ++j) {
      if (!is_data(j)) continue;
      const std::vector<std::string> v = split_commas(lines_[j]);
      std::vector<std::int64_t> add;
      if (generate) {
        std::int64_t a = 0, b = 0, step = 1;
        if (v.size() < 2 || v.size() > 3 || !parse_int(v[0], a) || !parse_int(v[1], b) ||
            (v.size() == 3 && !parse_int(v[2], step)) || a <= 0 || b < a || step <= 0)
          fail(j, "GENERATE: expected 'first, last[, increment]', positive, first <= last");
        if ((b - a) / step > 100'000'000) fail(j, "GENERATE: more than 10^8 members");
        for (std::int64_t k = a; k <= b; k += step) add.push_back(k);
      } else {
        for (const std::string& item : v) {
          if (item.empty()) continue;
          std::int64_t id;
          if (parse_int(item, id) && id > 0) {
            add.push_back(id);
            continue;
          }
          // A set's name: its members.
          const auto other = std::find_if(mesh_.sets.begin(), mesh_.sets.end(), [&](const Set& s) {
            return upper(s.name) == upper(item);
          });
          if (other == mesh_.sets.end())
            fail(j, fmt::format("'{}' is neither {} number nor the name of a set defined above",
                                item, elements ? "an element" : "a node"));
          const std::vector<std::int64_t>& m = elements ? other->elements : other->nodes;
          add.insert(add.end(), m.begin(), m.end());
        }
      }
      Set& s = mesh_.sets[index];
      (elements ? s.elements : s.nodes)
          .insert((elements ? s.elements : s.nodes).end(), add.begin(), add.end());
      if (elements)
        element_lines_[index].insert(element_lines_[index].end(), add.size(),
                                     static_cast<int>(j + 1));
      else
        for (std::int64_t id : add)
          if (!mesh_.nodes.count(id))
            fail(j, fmt::format("*NSET {}: node {} is not defined (above)", s.name, id));
    }
  }

  // An element set may be given before its elements: its members are checked at the end.
  void resolve_element_sets() const {
    for (std::size_t s = 0; s < mesh_.sets.size(); ++s)
      for (std::size_t k = 0; k < mesh_.sets[s].elements.size(); ++k)
        if (!element_ids_.count(mesh_.sets[s].elements[k]))
          throw InputError(SourceLoc{path_, element_lines_[s][k], 1, key_},
                           fmt::format("*ELSET {}: element {} is not defined", mesh_.sets[s].name,
                                       mesh_.sets[s].elements[k]));
  }

  std::string path_, key_;
  std::vector<std::string> lines_;
  Mesh mesh_;
  std::unordered_set<std::int64_t> element_ids_;
  std::vector<std::vector<int>> element_lines_;  // per set: the line of each element member
};

// ---- Gmsh .msh ----

#ifdef PERIDOT_HAVE_GMSH
// The Gmsh reader is a module of its own (geometry/gmsh_reader.cpp), opened on the first .msh a
// run reads: linked in, Gmsh's libraries (OpenCASCADE, FLTK) would load with every run of
// peridot and add about 40 MB to each process. PERIDOT_GMSH_PLUGIN in the environment names
// another copy of the module.
using ReadMsh = int (*)(const char* path, void* mesh, char* error, std::size_t error_size);

ReadMsh gmsh_reader(const SourceLoc& mesh_loc) {
  static ReadMsh read = nullptr;
  if (read) return read;
  std::vector<std::string> tried;
  if (const char* env = std::getenv("PERIDOT_GMSH_PLUGIN")) tried.emplace_back(env);
  tried.emplace_back(PERIDOT_GMSH_PLUGIN_INSTALLED);
  tried.emplace_back(PERIDOT_GMSH_PLUGIN_BUILT);
  std::string why;
  for (const std::string& path : tried) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) continue;
    void* lib = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
      why += fmt::format("; {}: {}", path, dlerror());
      continue;
    }
    read = reinterpret_cast<ReadMsh>(dlsym(lib, "peridot_gmsh_read_msh"));
    if (read) return read;
    why += fmt::format("; {}: no peridot_gmsh_read_msh", path);
  }
  std::string list;
  for (const auto& t : tried) list += (list.empty() ? "" : ", ") + t;
  throw InputError(mesh_loc, fmt::format("this Peridot reads .msh meshes through its Gmsh module, "
                                         "which is not found or does not load (looked for {}{})",
                                         list, why));
}

Mesh read_msh(const std::string& path, const SourceLoc& mesh_loc) {
  {
    // Gmsh reads a file that is no MSH file as a .geo script, which can run commands: only a
    // file that starts as a mesh is given to it.
    std::ifstream in(path, std::ios::binary);
    std::string first;
    if (!in) throw InputError(mesh_loc, fmt::format("cannot open the mesh file '{}'", path));
    std::getline(in, first);
    if (trim(first) != "$MeshFormat")
      throw InputError(mesh_loc, fmt::format("'{}' is not a Gmsh MSH file: its first line is "
                                             "not '$MeshFormat'",
                                             path));
  }
  const ReadMsh read = gmsh_reader(mesh_loc);
  Mesh mesh;
  char error[1024] = {0};
  if (read(path.c_str(), &mesh, error, sizeof error) != 0)
    throw InputError(mesh_loc, fmt::format("Gmsh cannot read '{}': {}", path, error));
  mesh.set_word = "physical group";
  return mesh;
}
#endif

}  // namespace

bool have_gmsh() {
#ifdef PERIDOT_HAVE_GMSH
  return true;
#else
  return false;
#endif
}

std::string mesh_format_problem(const std::string& path) {
  const std::string ext = upper(std::filesystem::path(path).extension().string());
  if (ext == ".INP") return "";
  if (ext == ".MSH")
    return have_gmsh() ? ""
                       : "this Peridot was built without Gmsh (Debian: libgmsh-dev), so it cannot "
                         "read .msh meshes; rebuild with it, or give the mesh as an Abaqus .inp";
  return fmt::format(
      "'{}' is not a mesh Peridot reads: expected a Gmsh .msh or an Abaqus .inp "
      "file (by its extension)",
      path);
}

MeshNodes read_mesh(const std::string& path, const std::string& group,
                    const std::vector<std::string>& sets, const SourceLoc& mesh_loc,
                    const SourceLoc& group_loc) {
  if (const std::string why = mesh_format_problem(path); !why.empty())
    throw InputError(mesh_loc, why);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(mesh_loc,
                     fmt::format("the mesh file '{}' does not exist or is not a file", path));
  const bool inp = upper(std::filesystem::path(path).extension().string()) == ".INP";
#ifdef PERIDOT_HAVE_GMSH
  const Mesh mesh = inp ? InpReader(path, mesh_loc).read() : read_msh(path, mesh_loc);
#else
  const Mesh mesh = InpReader(path, mesh_loc).read();
  (void)inp;
#endif
  return finish(mesh, path, group, sets, mesh_loc, group_loc);
}

ElementGeometry tet_geometry(const Vec3 (&p)[4]) {
  const Vec3 a = p[1] - p[0], b = p[2] - p[0], c = p[3] - p[0];
  const double volume = dot(a, cross(b, c)) / 6.0;
  return {volume, 0.25 * (p[0] + p[1] + p[2] + p[3])};
}

ElementGeometry hex_geometry(const Vec3 (&p)[8]) {
  // The reference corners of the nodes, in the order of Gmsh and Abaqus.
  static constexpr double kCorner[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                           {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  const double g = 1.0 / std::sqrt(3.0);
  double volume = 0;
  Vec3 moment{0, 0, 0};
  for (int q = 0; q < 8; ++q) {
    const double r[3] = {kCorner[q][0] * g, kCorner[q][1] * g, kCorner[q][2] * g};
    Vec3 dx[3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // dx/dxi, dx/deta, dx/dzeta
    Vec3 x{0, 0, 0};
    for (int i = 0; i < 8; ++i) {
      const double* c = kCorner[i];
      const double f[3] = {1 + c[0] * r[0], 1 + c[1] * r[1], 1 + c[2] * r[2]};
      x = x + (f[0] * f[1] * f[2] / 8.0) * p[i];
      dx[0] = dx[0] + (c[0] * f[1] * f[2] / 8.0) * p[i];
      dx[1] = dx[1] + (f[0] * c[1] * f[2] / 8.0) * p[i];
      dx[2] = dx[2] + (f[0] * f[1] * c[2] / 8.0) * p[i];
    }
    const double det = dot(dx[0], cross(dx[1], dx[2]));  // Gauss weight 1
    volume += det;
    moment = moment + det * x;
  }
  return {volume, (1.0 / volume) * moment};
}

}  // namespace peridot::geometry
