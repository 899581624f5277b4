#pragma once
// Nodes from an Exodus II mesh (a block's `nodes: {exodus: FILE, block_id: N}`), read with
// Debian's libexodusii as Peridigm's Exodus discretization reads one: one node per element at
// the element's centroid carrying the element's volume (geometry/mesh.hpp's rule and code: the
// 2x2x2 Gauss integrals of a trilinear hex, a tet's exact ones), from the element blocks whose
// elements are linear solids: HEX8 (types HEX, HEX8, HEXAHEDRON) and TET4 (TET, TET4, TETRA,
// TETRA4), nodes in Exodus's order (which is Gmsh's and Abaqus's), and SPHERE elements (a
// Peridigm sphere mesh, or Peridot's own Exodus output): a node at the sphere's node with the
// volume of its second attribute, as Peridigm reads them. block_id takes that element block
// alone; without it, every block (a block of faces, edges or points makes no nodes).
// Peridigm reads a 20-node hex or 10-node tet as its corner nodes; Peridot refuses them, and
// every other solid (wedges, pyramids), by name, as it does in a .msh or .inp: a quadratic
// element's volume is not its corners' volume.
//
// Sets, usable as Peridot node sets by name (`node_sets: {NAME: {mesh_set: SET}}`):
//   - each node set: named as the file names it, or "nodelist_ID" when unnamed (Peridigm's
//     name for it);
//   - each side set, by the nodes of its faces: named as the file names it, or "surface_ID"
//     (SEACAS's name for an unnamed side set; Peridigm reads no side sets);
//   - each element block: its name, or "block_ID" (Peridigm's name), selecting its elements.
// A set of mesh nodes selects the block nodes of every element with a node in it: Peridigm's
// rule for an Exodus node set (its sphere nodes are the elements that contain a node of the
// set), here for side sets too.
//
// Every rank of a distributed run reads the same (serial) file. Errors are InputErrors naming
// the file and the deck key (`blocks.NAME.nodes.exodus`, `...block_id`): a missing file, one
// that is not an Exodus file (netCDF cannot open it, or it lacks an Exodus header), a block_id
// the file has not (with the ids it has), no element of a supported type.
#include <cstdint>
#include <string>
#include <vector>

#include "peridot/core/error.hpp"
#include "peridot/geometry/mesh.hpp"

namespace peridot::geometry {

// Whether this build reads and writes Exodus files (built with libexodusii-dev).
bool have_exodus();

// block_id: the element block to read, or -1 for every block.
MeshNodes read_exodus_mesh(const std::string& path, std::int64_t block_id,
                           const std::vector<std::string>& sets, const SourceLoc& file_loc,
                           const SourceLoc& block_loc);

}  // namespace peridot::geometry
