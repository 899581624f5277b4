// The Gmsh module of geometry/mesh.cpp: reads a .msh file through the Gmsh C++ API (Debian's
// libgmsh-dev) into the mesh data of mesh_data.hpp. It is a library of its own, which mesh.cpp
// opens (dlopen) when a run reads its first .msh, so that Gmsh's libraries load only then.
// mesh.cpp has checked that the file starts as an MSH file; what the mesh means (elements,
// groups, volumes) is decided there.
#include <gmsh.h>
#include <omp.h>

#include <cstddef>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "peridot/geometry/mesh_data.hpp"

namespace {

using peridot::geometry::Mesh;
using peridot::geometry::Set;
using peridot::geometry::Solid;

// One Gmsh session, quiet, finalised on every path out; OpenMP's thread count restored (Gmsh
// sets it to its General.NumThreads).
class GmshSession {
 public:
  GmshSession() : threads_(omp_get_max_threads()) {
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    omp_set_num_threads(threads_);
  }
  ~GmshSession() {
    try {
      gmsh::finalize();
    } catch (...) {
    }
    omp_set_num_threads(threads_);
  }
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

 private:
  int threads_;
};

}  // namespace

// Fills *out (a Mesh) from the file; returns 0, or 1 with Gmsh's reason in error.
extern "C" int peridot_gmsh_read_msh(const char* path_c, void* out, char* error,
                                     std::size_t error_size) {
  Mesh& mesh = *static_cast<Mesh*>(out);
  auto failed = [&](const std::string& why) {
    std::snprintf(error, error_size, "%s", why.c_str());
    return 1;
  };
  GmshSession session;
  try {
    gmsh::open(path_c);
    std::vector<std::size_t> tags;
    std::vector<double> coord, param;
    gmsh::model::mesh::getNodes(tags, coord, param, -1, -1, false, false);
    for (std::size_t k = 0; k < tags.size(); ++k)
      mesh.nodes[static_cast<std::int64_t>(tags[k])] = {coord[3 * k], coord[3 * k + 1],
                                                        coord[3 * k + 2]};
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> etags, ntags;
    gmsh::model::mesh::getElements(types, etags, ntags, -1, -1);
    for (std::size_t t = 0; t < types.size(); ++t) {
      std::string name;
      int dim, order, per, primary;
      std::vector<double> local;
      gmsh::model::mesh::getElementProperties(types[t], name, dim, order, per, local, primary);
      const int read = types[t] == 4 ? 4 : types[t] == 5 ? 8 : 0;  // Gmsh's tet 4, hex 8
      for (std::size_t k = 0; k < etags[t].size(); ++k) {
        const auto id = static_cast<std::int64_t>(etags[t][k]);
        if (dim == 3) {
          Solid e;
          e.id = id;
          e.nodes_per = read;
          e.type = name;
          for (int n = 0; n < read; ++n)
            e.node[static_cast<std::size_t>(n)] =
                static_cast<std::int64_t>(ntags[t][static_cast<std::size_t>(per) * k + n]);
          mesh.solids.push_back(e);
        }
      }
      if (dim < 3) mesh.other_types[name] += etags[t].size();
    }
    gmsh::vectorpair groups;
    gmsh::model::getPhysicalGroups(groups);
    for (const auto& [dim, tag] : groups) {
      Set s;
      gmsh::model::getPhysicalName(dim, tag, s.name);
      if (s.name.empty()) s.name = std::to_string(tag);
      if (dim == 3) {
        std::vector<int> entities;
        gmsh::model::getEntitiesForPhysicalGroup(dim, tag, entities);
        for (int entity : entities) {
          gmsh::model::mesh::getElements(types, etags, ntags, 3, entity);
          for (const auto& list : etags)
            for (std::size_t e : list) s.elements.push_back(static_cast<std::int64_t>(e));
        }
      } else {
        gmsh::model::mesh::getNodesForPhysicalGroup(dim, tag, tags, coord);
        for (std::size_t n : tags) s.nodes.push_back(static_cast<std::int64_t>(n));
      }
      mesh.sets.push_back(std::move(s));
    }
  } catch (const std::string& why) {
    return failed(why);
  } catch (const std::exception& e) {
    return failed(e.what());
  } catch (...) {
    std::string why;
    try {
      gmsh::logger::getLastError(why);
    } catch (...) {
    }
    return failed(why.empty() ? "an unknown error" : why);
  }
  return 0;
}
