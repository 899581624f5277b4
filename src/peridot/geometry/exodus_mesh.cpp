#include "peridot/geometry/exodus_mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "peridot/geometry/mesh_data.hpp"

#ifdef PERIDOT_HAVE_EXODUS
#include <exodusII.h>
#endif

namespace peridot::geometry {

bool have_exodus() {
#ifdef PERIDOT_HAVE_EXODUS
  return true;
#else
  return false;
#endif
}

#ifndef PERIDOT_HAVE_EXODUS
MeshNodes read_exodus_mesh(const std::string&, std::int64_t, const std::vector<std::string>&,
                           const SourceLoc& file_loc, const SourceLoc&) {
  throw InputError(file_loc, "this Peridot was built without Exodus II (Debian: libexodusii-dev)");
}
#else

namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// The corner count of a linear solid type read; 0 for another solid; -1 for no solid.
int solid_nodes(const std::string& type, int per) {
  const std::string t = upper(type);
  if ((t == "HEX" || t == "HEX8" || t == "HEXAHEDRON") && per == 8) return 8;
  if ((t == "TET" || t == "TET4" || t == "TETRA" || t == "TETRA4") && per == 4) return 4;
  for (const char* solid : {"HEX", "TET", "WEDGE", "PYRAMID"})
    if (t.rfind(solid, 0) == 0) return 0;
  return -1;
}

class Reader {
 public:
  Reader(const std::string& path, const SourceLoc& loc) : path_(path), loc_(loc) {
    ex_opts(0);  // errors come back as status codes; nothing printed, never abort
    int cpu = sizeof(double), io = 0;
    float version = 0;
    id_ = ex_open(path.c_str(), EX_READ, &cpu, &io, &version);
    if (id_ < 0)
      throw InputError(loc, fmt::format("'{}' is not an Exodus II file that can be read: "
                                        "netCDF cannot open it ({}); expected an Exodus II "
                                        "mesh (.g, .e, .exo)",
                                        path, why()));
    const auto used = ex_inquire_int(id_, EX_INQ_DB_MAX_USED_NAME_LENGTH);
    name_length_ = static_cast<int>(std::max<std::int64_t>(used, 32));
    ex_set_max_name_length(id_, name_length_);
  }
  ~Reader() { ex_close(id_); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  Mesh read(std::int64_t block_id, const SourceLoc& block_loc) {
    Mesh mesh;
    mesh.set_word = "set";
    char title[MAX_LINE_LENGTH + 1] = {0};
    int dim = 0, nodes = 0, elems = 0, blocks = 0, nsets = 0, ssets = 0;
    ok("its header (ex_get_init)",
       ex_get_init(id_, title, &dim, &nodes, &elems, &blocks, &nsets, &ssets));
    if (dim != 3)
      throw InputError(loc_, fmt::format("'{}' is a {}D Exodus mesh: its solid elements make the "
                                         "nodes of a 3D model, and it has no 3D coordinates",
                                         path_, dim));
    const auto n = static_cast<std::size_t>(nodes);
    std::vector<double> x(n), y(n), z(n);
    if (nodes > 0) ok("the node coordinates", ex_get_coord(id_, x.data(), y.data(), z.data()));
    for (std::size_t i = 0; i < n; ++i)
      mesh.nodes[static_cast<std::int64_t>(i) + 1] = {x[i], y[i], z[i]};  // local numbers
    std::vector<int> element_map(static_cast<std::size_t>(elems));
    if (elems > 0) ok("the element map", ex_get_id_map(id_, EX_ELEM_MAP, element_map.data()));

    std::vector<int> ids(static_cast<std::size_t>(blocks));
    if (blocks > 0) ok("the element block ids", ex_get_ids(id_, EX_ELEM_BLOCK, ids.data()));
    const std::vector<std::string> block_names = names(EX_ELEM_BLOCK, ids, "block_");
    if (block_id >= 0 && std::find(ids.begin(), ids.end(), block_id) == ids.end()) {
      std::string list;
      for (std::size_t b = 0; b < ids.size(); ++b)
        list += fmt::format("{}{} ({})", list.empty() ? "" : ", ", ids[b], block_names[b]);
      throw InputError(block_loc,
                       fmt::format("'{}' has no element block with id {}; its blocks: {}", path_,
                                   block_id, list.empty() ? std::string("(none)") : list));
    }
    std::size_t first = 0;  // the block's first element (0-based, in file order)
    for (std::size_t b = 0; b < ids.size(); ++b) {
      char type[MAX_STR_LENGTH + 1] = {0};
      int count = 0, per = 0, edges = 0, faces = 0, attrs = 0;
      ok("an element block",
         ex_get_block(id_, EX_ELEM_BLOCK, ids[b], type, &count, &per, &edges, &faces, &attrs));
      std::vector<int> conn(static_cast<std::size_t>(count) * static_cast<std::size_t>(per));
      if (!conn.empty())
        ok("an element block's connectivity",
           ex_get_conn(id_, EX_ELEM_BLOCK, ids[b], conn.data(), nullptr, nullptr));
      const bool sphere = upper(type) == "SPHERE" && per == 1;
      const int read = sphere ? 1 : solid_nodes(type, per);
      const bool taken = block_id < 0 || block_id == ids[b];
      // A sphere's volume is its second attribute, as Peridigm reads it (the first is its
      // radius); a sphere mesh from Peridot's own Exodus output reads back so.
      std::vector<double> attr(static_cast<std::size_t>(count) * static_cast<std::size_t>(attrs));
      if (sphere && taken && count > 0) {
        if (attrs < 2)
          throw InputError(loc_, fmt::format("'{}': the SPHERE elements of element block {} have "
                                             "{} attribute(s); their volume is read from the "
                                             "second (radius, volume), as Peridigm reads it",
                                             path_, ids[b], attrs));
        ok("a sphere block's attributes", ex_get_attr(id_, EX_ELEM_BLOCK, ids[b], attr.data()));
      }
      Set set{block_names[b], {}, {}};
      for (std::size_t e = 0; e < static_cast<std::size_t>(count); ++e) {
        const std::int64_t eid = element_map[first + e];
        set.elements.push_back(eid);
        const int* en = conn.data() + e * static_cast<std::size_t>(per);
        if (read >= 0 && taken) {
          Solid s;
          s.id = eid;
          s.nodes_per = read;
          s.type = fmt::format("{} ({} nodes, element block {})", type, per, ids[b]);
          if (sphere) s.volume = attr[e * static_cast<std::size_t>(attrs) + 1];
          for (int k = 0; k < read; ++k) s.node[static_cast<std::size_t>(k)] = en[k];
          mesh.solids.push_back(s);
        } else {
          mesh.others.emplace(eid, std::vector<std::int64_t>(en, en + per));
        }
      }
      if ((read < 0 || !taken) && count > 0)
        mesh.other_types[fmt::format("{} (element block {}{})", type, ids[b],
                                     taken ? "" : ", not taken")] +=
            static_cast<std::size_t>(count);
      first += static_cast<std::size_t>(count);
      mesh.sets.push_back(std::move(set));
    }

    // Node sets, then side sets (by their faces' nodes).
    std::vector<int> nset_ids(static_cast<std::size_t>(nsets)),
        sset_ids(static_cast<std::size_t>(ssets));
    if (nsets > 0) ok("the node set ids", ex_get_ids(id_, EX_NODE_SET, nset_ids.data()));
    if (ssets > 0) ok("the side set ids", ex_get_ids(id_, EX_SIDE_SET, sset_ids.data()));
    const auto nset_names = names(EX_NODE_SET, nset_ids, "nodelist_");
    const auto sset_names = names(EX_SIDE_SET, sset_ids, "surface_");
    for (std::size_t k = 0; k < nset_ids.size(); ++k) {
      int count = 0, factors = 0;
      ok("a node set", ex_get_set_param(id_, EX_NODE_SET, nset_ids[k], &count, &factors));
      std::vector<int> list(static_cast<std::size_t>(count));
      if (count > 0)
        ok("a node set", ex_get_set(id_, EX_NODE_SET, nset_ids[k], list.data(), nullptr));
      mesh.sets.push_back(Set{nset_names[k], {}, {list.begin(), list.end()}});
    }
    for (std::size_t k = 0; k < sset_ids.size(); ++k) {
      int sides = 0, factors = 0;
      ok("a side set", ex_get_set_param(id_, EX_SIDE_SET, sset_ids[k], &sides, &factors));
      int length = 0;
      if (sides > 0) ok("a side set", ex_get_side_set_node_list_len(id_, sset_ids[k], &length));
      std::vector<int> per_side(static_cast<std::size_t>(sides)),
          list(static_cast<std::size_t>(length));
      if (sides > 0)
        ok("a side set's nodes",
           ex_get_side_set_node_list(id_, sset_ids[k], per_side.data(), list.data()));
      mesh.sets.push_back(Set{sset_names[k], {}, {list.begin(), list.end()}});
    }
    return mesh;
  }

 private:
  std::string why() const {
    const char* msg = nullptr;
    const char* func = nullptr;
    int code = 0;
    ex_get_err(&msg, &func, &code);
    return msg && *msg ? msg : "no reason given";
  }
  void ok(const char* what, int status) const {
    if (status < 0)
      throw InputError(
          loc_, fmt::format("cannot read {} from the Exodus file '{}': {}", what, path_, why()));
  }
  // The entities' names, or prefix + id for those without one.
  std::vector<std::string> names(ex_entity_type type, const std::vector<int>& ids,
                                 const char* prefix) const {
    std::vector<std::string> out;
    for (int id : ids) {
      std::string name(static_cast<std::size_t>(name_length_) + 1, '\0');
      ok("a name", ex_get_name(id_, type, id, name.data()));
      name.resize(name.find('\0'));
      out.push_back(name.empty() ? fmt::format("{}{}", prefix, id) : name);
    }
    return out;
  }

  std::string path_;
  SourceLoc loc_;
  int id_ = -1;
  int name_length_ = 32;
};

}  // namespace

MeshNodes read_exodus_mesh(const std::string& path, std::int64_t block_id,
                           const std::vector<std::string>& sets, const SourceLoc& file_loc,
                           const SourceLoc& block_loc) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(file_loc,
                     fmt::format("the Exodus file '{}' does not exist or is not a file", path));
  {
    // netCDF opens its classic files (which start "CDF") and HDF5 ones ("\x89HDF"); anything
    // else is named as such rather than by netCDF's "unknown file format".
    std::ifstream in(path, std::ios::binary);
    char head[4] = {0};
    in.read(head, 4);
    const std::string h(head, static_cast<std::size_t>(in.gcount()));
    if (h.rfind("CDF", 0) != 0 && h != "\x89HDF")
      throw InputError(file_loc, fmt::format("'{}' is not an Exodus II file: it is no netCDF file "
                                             "(its first bytes are neither 'CDF' nor HDF5's); "
                                             "expected an Exodus II mesh (.g, .e, .exo)",
                                             path));
  }
  Reader reader(path, file_loc);
  const Mesh mesh = reader.read(block_id, block_loc);
  return finish(mesh, path, "", sets, file_loc, block_loc);
}

#endif

}  // namespace peridot::geometry
