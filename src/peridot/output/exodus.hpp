#pragma once
// Exodus II output (`output.format: [vtu, exodus]`), written with Debian's libexodusii (the
// SEACAS Exodus 6 C API over netCDF) the way Peridigm writes its results, so that what reads
// Peridigm's output (ParaView's Exodus reader, SEACAS tools such as epu and exodiff) reads
// Peridot's:
//   - the nodes at their reference positions, and one SPHERE element per node, in one element
//     block per Peridot block (id = the block's index + 1, named as the block). Each sphere has
//     two attributes, `radius` and `volume`, in the order Peridigm reads a sphere mesh (the
//     radius of the sphere of the node's volume, then the volume), so that the file is also a
//     sphere mesh that `nodes: {exodus: FILE}` and Peridigm read back node for node;
//   - the node and element number maps: the nodes' global ids + 1 (1-based, as Exodus counts);
//   - one time step per field frame, at the frame's time (a quasi-static run: its load
//     parameter), holding a nodal variable per component of every array the frame has, named
//     as Peridigm names them: a scalar under its name, a 3-vector as NAMEX, NAMEY, NAMEZ
//     (which ParaView's Exodus reader joins into a vector NAME, as the .vtu frames have it), a
//     symmetric tensor (6, in the frames' order xx, yy, zz, xy, yz, xz) as NAMEXX, NAMEYY,
//     NAMEZZ, NAMEXY, NAMEYZ, NAMEZX, another width as NAME_1 ... NAME_k; integer arrays
//     (block, id, fragment) as doubles, which hold them exactly;
//   - a global variable per history column (history.csv's names), holding the column's value
//     at the frame's step.
// A distributed run writes one file per rank, of its owned nodes, named as Peridigm (Nemesis
// style) names them: BASE.NP.RANK, RANK zero-padded to the width of NP (`fields.e.3.0`);
// SEACAS's epu joins them into one by the number maps.
//
// Every call is checked: a failed write (a full disk, a quota, an I/O error, which netCDF
// reports when it writes its buffers) throws std::runtime_error naming the file and the
// library's reason. A frame is flushed to the file (ex_update) as it is written, so a stopped
// run leaves a file that holds its frames so far. Not thread-safe (the library is not).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "peridot/output/vtu.hpp"  // PointArray

namespace peridot::output {

// The file of rank `rank` of `ranks` for base (base itself on one process).
std::filesystem::path exodus_rank_path(const std::filesystem::path& base, int rank, int ranks);

// The nodal variable names of an array (above).
std::vector<std::string> exodus_variable_names(const std::string& name, int components);

// What the file holds besides its time steps.
struct ExodusLayout {
  std::size_t num_nodes = 0;
  const double* points = nullptr;        // 3 n, interleaved
  const double* volume = nullptr;        // n
  const std::int32_t* block = nullptr;   // n: the block index of each node
  const std::int64_t* id = nullptr;      // n: global ids (0-based)
  std::vector<std::string> block_names;  // every block (also those without nodes here)
  std::string title;
};

class ExodusWriter {
 public:
  // Creates path (replacing a file there) with the layout, the nodal variables of arrays (their
  // names and widths; the data are not read) and the global variables named globals.
  ExodusWriter(const std::filesystem::path& path, const ExodusLayout& layout,
               const std::vector<PointArray>& arrays, const std::vector<std::string>& globals);
  // Opens a file this class wrote, to add time steps after its first `keep` (a continued run,
  // run/checkpoint.hpp): the steps after them are dropped (the file is rewritten without them).
  // The variables must be those of arrays and globals, and its nodes these num_nodes of global
  // ids ids (0-based), in this order; else std::runtime_error naming the file.
  static ExodusWriter resume(const std::filesystem::path& path, std::size_t keep,
                             const std::vector<PointArray>& arrays,
                             const std::vector<std::string>& globals, std::size_t num_nodes,
                             const std::int64_t* ids);
  ~ExodusWriter();
  ExodusWriter(ExodusWriter&& o) noexcept;
  ExodusWriter(const ExodusWriter&) = delete;
  ExodusWriter& operator=(const ExodusWriter&) = delete;
  ExodusWriter& operator=(ExodusWriter&&) = delete;

  // Adds a time step: the arrays (as given to the constructor, num_nodes values each) and the
  // global variables' values.
  void step(double time, const std::vector<PointArray>& arrays, const std::vector<double>& globals);
  std::size_t steps() const { return steps_; }
  const std::filesystem::path& path() const { return path_; }
  // Closes the file, checked.
  void close();

 private:
  ExodusWriter() = default;
  // The constructor's work after ex_create (the caller closes the file when it throws).
  void define(const ExodusLayout& layout, const std::vector<PointArray>& arrays,
              const std::vector<std::string>& globals);
  std::filesystem::path path_;
  int file_ = -1;
  std::size_t num_nodes_ = 0, num_nodal_ = 0, num_globals_ = 0, steps_ = 0;
};

// An Exodus file read whole: what ExodusWriter writes (tests, `resume`). Every failure throws
// std::runtime_error naming the file.
struct ExodusResults {
  struct Block {
    std::int64_t id = 0;
    std::string name, type;
    std::size_t count = 0;
    int nodes_per = 0;
    std::vector<std::int64_t> connectivity;  // 1-based node numbers, count x nodes_per
    std::vector<std::string> attribute_names;
    std::vector<double> attributes;  // count x attribute_names.size()
  };
  std::string title;
  std::size_t num_nodes = 0;
  std::vector<double> x, y, z;
  std::vector<std::int64_t> node_map, element_map;
  std::vector<Block> blocks;
  std::vector<double> times;
  std::vector<std::string> nodal_names, global_names;
  std::vector<std::vector<std::vector<double>>> nodal;  // [step][variable][node]
  std::vector<std::vector<double>> globals;             // [step][variable]

  // The values of nodal variable name at time step s (0-based); throws if absent.
  const std::vector<double>& nodal_values(std::size_t s, const std::string& name) const;
};
ExodusResults read_exodus_results(const std::filesystem::path& path);

}  // namespace peridot::output
