#pragma once
// The deck keys of Exodus II input and output, read here rather than in deck.cpp:
//   - `output.format: [vtu, exodus]`: which frames a run writes. A list (or one name) of
//     `vtu` (ParaView .vtu frames and fields.pvd, output/vtu.hpp) and `exodus` (OUT/fields.e, or
//     one fields.e.NP.RANK per rank; output/exodus.hpp); default [vtu];
//   - a block's `nodes: {exodus: FILE, block_id: N}`: the elements of an Exodus II mesh as nodes
//     (geometry/exodus_mesh.hpp), those of element block N alone when block_id is given.
// Both are refused, naming the key, by a Peridot built without libexodusii.
#include <filesystem>

#include "peridot/config/config.hpp"
#include "peridot/config/reader.hpp"

namespace peridot::config {

// Reads r's `format` (r: the output section) into o.
void read_output_format(const MapReader& r, Output& o);
// The resolved deck's form of o's formats.
YAML::Node output_format_record(const Output& o);

// Whether block b's `nodes` is an Exodus mesh ({exodus: ...}).
bool names_exodus_nodes(const MapReader& b);
// Reads block b's `nodes: {exodus: FILE, block_id: N}` into blk (FILE resolved against base_dir).
void read_exodus_nodes(const MapReader& b, Block& blk, const std::filesystem::path& base_dir,
                       int dimension);

}  // namespace peridot::config
