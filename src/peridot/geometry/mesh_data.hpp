#pragma once
// A mesh as geometry/mesh.cpp reads it, before it becomes a block's nodes: the data that the
// Abaqus reader (inp_reader.cpp), the Gmsh module (gmsh_reader.cpp, a library of its own that
// mesh.cpp opens when it reads a .msh) and the Exodus reader (exodus_mesh.cpp) fill alike. Not
// for use beyond those files.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "peridot/core/error.hpp"
#include "peridot/core/vec3.hpp"

namespace peridot::geometry {

// A solid element: a linear tet or hex, or one of another type (refused if a block takes it).
struct Solid {
  std::int64_t id = 0;
  int nodes_per = 0;  // 4 (tet), 8 (hex), 1 (an Exodus sphere), 0 (not read: type names it)
  std::array<std::int64_t, 8> node{};
  std::string type;   // the format's name of the type
  int line = 0;       // .inp: the element's line
  double volume = 0;  // a sphere: its volume (its Exodus attribute)
};

// A named set: the elements it holds (any dimension, by id) and the mesh nodes it holds.
struct Set {
  std::string name;
  std::vector<std::int64_t> elements;
  std::vector<std::int64_t> nodes;
};

// A mesh as read: what finish() turns into block nodes.
struct Mesh {
  std::unordered_map<std::int64_t, Vec3> nodes;
  std::vector<Solid> solids;
  // The elements that are not solids (faces, edges, points): their nodes, for the node sets.
  std::unordered_map<std::int64_t, std::vector<std::int64_t>> others;
  std::map<std::string, std::size_t> other_types;  // their type names and counts
  std::vector<Set> sets;
  bool case_insensitive = false;  // Abaqus names
  const char* set_word = "set";   // "physical group" or "element set"
};

struct MeshNodes;
// The block's nodes of a mesh read (mesh.cpp): its solids (those of group, or all), their
// centroids and volumes, and the nodes each of sets selects (geometry/mesh.hpp says how).
MeshNodes finish(const Mesh& mesh, const std::string& path, const std::string& group,
                 const std::vector<std::string>& sets, const SourceLoc& mesh_loc,
                 const SourceLoc& group_loc);

}  // namespace peridot::geometry
