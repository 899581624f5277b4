// The fuzzed entry points (entry.hpp): the real readers, fed from a scratch folder of this
// process where a reader takes a file.
#include "entry.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "peridot/config/config.hpp"
#include "peridot/core/error.hpp"
#include "peridot/geometry/lattice.hpp"
#include "peridot/loading/expression.hpp"
#include "peridot/post/frames.hpp"
#include "peridot/problem/limits.hpp"

namespace peridot::fuzz {

namespace fs = std::filesystem;

namespace {

// A folder of this process's own, removed when it exits normally.
const fs::path& scratch() {
  struct Folder {
    fs::path path;
    Folder() : path(fs::temp_directory_path() / ("peridot-fuzz-" + std::to_string(getpid()))) {
      fs::create_directories(path);
    }
    ~Folder() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const Folder folder;
  return folder.path;
}

fs::path write(const std::string& name, std::string_view data) {
  const fs::path p = scratch() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  if (!out) throw std::runtime_error("cannot write the fuzz input to " + p.string());
  return p;
}

// A deck whose one block is the node file the fuzzer writes.
const char* const kNodeDeck = R"(discretization: {spacing: 1.0e-3, horizon_factor: 3.015}
blocks:
  - {name: plate, material: steel, nodes: {file: nodes.txt}}
materials:
  steel: {model: pmb, density: 8000, youngs_modulus: 191.0e9, failure: {critical_stretch: 0.01}}
solver: {type: explicit, time_step: 1.0e-8, steps: 5}
)";

// What `peridot post` does with a frame's arrays: reads them as doubles or integers.
void convert_arrays(const post::Frame& frame) {
  for (const post::PointData& a : frame.arrays) {
    (void)frame.doubles(a.name);
    if (a.type != post::ScalarType::Float64) (void)frame.integers(a.name);
  }
}

}  // namespace

void deck(std::string_view data) {
  try {
    const config::Config cfg = config::parse_deck(std::string(data), "fuzz.yaml", scratch());
    check_lattices(cfg);
  } catch (const InputError&) {
  }
}

void node_file(std::string_view data) {
  const fs::path file = write("nodes.txt", data);
  static const config::Config cfg = config::parse_deck(kNodeDeck, "nodes.yaml", scratch());
  try {
    (void)geometry::read_node_file(file.string(), 1);
    const geometry::NodeCloud cloud = geometry::read_node_file(file.string(), -1);
    if (!cloud.position.empty()) check_nodes(cfg, {cloud});
  } catch (const InputError&) {
  }
  // Read in parts (a distributed run's region setup, problem/region.cpp), the file gives the
  // whole read's nodes and lines, or its error.
  geometry::NodeCloud whole;
  std::string whole_error;
  try {
    whole = geometry::read_node_file(file.string(), 1);
  } catch (const InputError& e) {
    whole_error = e.what();
  }
  for (const int parts : {1, 2, 3, 7}) {
    geometry::NodeCloud joined;
    std::string error;
    int first = 1;
    for (int p = 0; p < parts; ++p) {
      const geometry::NodeFilePart part = geometry::read_node_file_part(file.string(), p, parts);
      try {
        if (error.empty()) geometry::parse_node_file_part(file.string(), part, first, 1, joined);
      } catch (const InputError& e) {
        error = e.what();
      }
      first += static_cast<int>(part.lines);
    }
    bool same = error == whole_error;
    if (same && error.empty()) {
      same = joined.line == whole.line && joined.volume == whole.volume &&
             joined.position.size() == whole.position.size();
      for (std::size_t i = 0; same && i < whole.position.size(); ++i)
        for (int d = 0; d < 3; ++d) same = same && joined.position[i][d] == whole.position[i][d];
    }
    if (!same)
      throw std::logic_error("the node file read in " + std::to_string(parts) +
                             " parts differs from the whole read: '" + error + "' against '" +
                             whole_error + "'");
  }
}

void expression(std::string_view data) {
  try {
    const Expression e{std::string(data), SourceLoc{"fuzz.yaml", 1, 1, "expression"}};
    const Expression copy = e;
    for (const double t : {0.0, 1e-3, -1.0}) try {
        (void)e(0.5, -2.0, 1e3, t);
        (void)copy.checked(-0.5, 2.0, 0.0, t, 7);
      } catch (const NonFiniteValue&) {
      }
  } catch (const std::invalid_argument&) {
  }
}

void frames(std::string_view data) {
  // A .vtu's raw data (with NUL bytes) follows its <AppendedData> tag; an index has none.
  const std::size_t nul = data.find('\0');
  const bool index = nul != std::string_view::npos &&
                     data.substr(0, nul).find("<AppendedData") == std::string_view::npos;
  const fs::path piece = write("piece.vtu", index ? data.substr(nul + 1) : data);
  try {
    convert_arrays(post::read_vtu(piece));
  } catch (const InputError&) {
  }
  if (!index) return;
  const fs::path pvtu = write("frame.pvtu", data.substr(0, nul));
  try {
    convert_arrays(post::read_pvtu(pvtu));
  } catch (const InputError&) {
  }
}

}  // namespace peridot::fuzz
