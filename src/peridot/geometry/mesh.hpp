#pragma once
// Nodes from a finite-element mesh (a block's `nodes: {mesh: FILE, group: NAME}`): Peridigm's
// discretization of a solid mesh, one node per element at the element's centroid carrying the
// element's volume.
//
// Formats:
//   - Gmsh MSH (.msh; 4.1, and the 2.2 and 4.0 that Gmsh also reads, ASCII or binary), read
//     through the Gmsh C++ API (Debian's libgmsh-dev) when Peridot is built with it
//     (PERIDOT_HAVE_GMSH), by the module gmsh_reader.cpp, which is opened with the first .msh
//     read (Gmsh's libraries would otherwise load with every run; PERIDOT_GMSH_PLUGIN in the
//     environment names another copy of it). Physical groups give the names: a volume group
//     (dimension 3) is a set of elements, a group of lower dimension (surfaces, curves,
//     points) a set of mesh nodes (the nodes of its elements). An unnamed group is named by
//     its number.
//   - Abaqus input (.inp), read here: Gmsh 4.8 cannot read it (it parses an .inp as a .geo
//     script). The subset read is a flat input file: *NODE (NSET=), *ELEMENT (TYPE=, ELSET=),
//     *ELSET and *NSET (GENERATE, set names among the members), comments '**'. Keywords that
//     move or create geometry (*PART, *ASSEMBLY, *INSTANCE, *INCLUDE, *NGEN, *NCOPY, *NFILL,
//     *ELGEN, *ELCOPY, *TRANSFORM, *SYSTEM, *PARAMETER, ...) are refused; the others (materials,
//     sections, steps, boundary conditions) are skipped with their data lines. An ELSET's solid
//     elements are a set of elements; an NSET, and an ELSET's other elements (faces, edges), a
//     set of mesh nodes. Abaqus names are case-insensitive, and so is their lookup here.
//
// Elements: the solid elements of the mesh (all, or those of the block's group) must be
// linear: the 4-node tetrahedron (Gmsh type 4; Abaqus C3D4, C3D4H) and the 8-node hexahedron
// (Gmsh type 5; Abaqus C3D8, C3D8R, C3D8H, C3D8I, C3D8RH), nodes in the usual order (a hex's
// face 1-2-3-4 then 5-6-7-8, right-handed: positive volume). Every other solid (10-node tets,
// 20- and 27-node hexes, prisms, pyramids) is refused by name, never dropped: it would take its
// volume out of the body. Faces, edges and points are never nodes; they serve the node sets.
//
// Volume and centroid of a hex: the integrals of det J and of x det J over the trilinear map
// of the reference cube, by 2x2x2 Gauss quadrature, which is exact for them (det J has degree
// at most 2 in each reference coordinate, x det J at most 3): the exact volume and centroid of
// a general (warped, non-planar-faced) trilinear hex, not |det J| at the centre. A tet's are
// |det|/6 and the mean of its nodes. An element whose volume is not above 1e-12 times the cube
// of its longest edge (zero, negative or inverted) is refused with its line (.inp) or number.
//
// Node sets (`node_sets: {NAME: {mesh_set: SET}}`): a set of elements selects the block nodes
// of those elements; a set of mesh nodes selects the block nodes of every element that has at
// least one node in it, as Peridigm turns an Exodus node set into a set of sphere elements.
//
// Errors are InputErrors naming the mesh file, the line where the format has one (.inp) and the
// deck key (`blocks.NAME.nodes.mesh`, `...group`). Gmsh is initialised for each read and finalised
// after, quiet (General.Terminal 0); it would otherwise leave OpenMP at one thread (Gmsh sets
// its own General.NumThreads), so the thread count is restored. Every rank of a distributed run
// reads the same file, as with node files. Not thread-safe (Gmsh is one global session), and not
// to be called while the process has a Gmsh session of its own open.
#include <cstdint>
#include <string>
#include <vector>

#include "peridot/core/error.hpp"
#include "peridot/geometry/lattice.hpp"

namespace peridot::geometry {

// Whether this build reads Gmsh meshes (built with libgmsh-dev).
bool have_gmsh();

// Why a path cannot be read as a mesh by its name alone (not .msh or .inp; .msh without Gmsh),
// or "" when it can.
std::string mesh_format_problem(const std::string& path);

struct MeshNodes {
  NodeCloud cloud;                     // one node per element: centroid, volume, .inp line
  std::vector<std::int64_t> element;   // the element number (Gmsh tag, Abaqus id) of each node
  std::vector<std::string> set_names;  // every set the mesh names (for "did you mean")
  // For each requested set: whether the mesh has it, and the cloud indices it selects (sorted).
  std::vector<bool> set_found;
  std::vector<std::vector<std::uint32_t>> set_nodes;
};

// Reads path's solid elements (those of group, or all when group is empty) as nodes, and the
// nodes each of sets selects. mesh_loc and group_loc are the deck's `mesh` and `group` keys:
// errors within an .inp name its line (with mesh_loc's key), the others the deck's key and
// the mesh file in their text.
MeshNodes read_mesh(const std::string& path, const std::string& group,
                    const std::vector<std::string>& sets, const SourceLoc& mesh_loc,
                    const SourceLoc& group_loc);

// The volume and centroid of a linear hex (8 nodes, the order above) and of a tet (4 nodes).
struct ElementGeometry {
  double volume;
  Vec3 centroid;
};
ElementGeometry hex_geometry(const Vec3 (&p)[8]);
ElementGeometry tet_geometry(const Vec3 (&p)[4]);

}  // namespace peridot::geometry
