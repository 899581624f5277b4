#pragma once
// The Abaqus .inp reader (inp_reader.cpp), and the text helpers it shares with mesh.cpp.
// Internal to geometry/: mesh.hpp's read_mesh is the way in.
#include <string>
#include <string_view>
#include <vector>

#include "peridot/core/error.hpp"
#include "peridot/geometry/mesh_data.hpp"

namespace peridot::geometry {

// The mesh of an Abaqus .inp file; InputError naming the file and line of what it cannot read.
Mesh read_inp(const std::string& path, const SourceLoc& mesh_loc);

namespace text {
std::string upper(std::string s);                         // ASCII upper case
std::string join(const std::vector<std::string>& names);  // "a, b, c"; "(none)" when empty
std::string trim(std::string_view s);                     // without leading and trailing space
}  // namespace text

}  // namespace peridot::geometry
