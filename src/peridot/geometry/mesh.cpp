#include "peridot/geometry/mesh.hpp"
#include "peridot/geometry/inp_reader.hpp"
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

using text::join;
using text::trim;
using text::upper;

bool same_name(const Mesh& mesh, const std::string& a, const std::string& b) {
  return mesh.case_insensitive ? upper(a) == upper(b) : a == b;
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
  const Mesh mesh = inp ? read_inp(path, mesh_loc) : read_msh(path, mesh_loc);
#else
  const Mesh mesh = read_inp(path, mesh_loc);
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
