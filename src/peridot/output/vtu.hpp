#pragma once
// ParaView output: VTK XML UnstructuredGrid (.vtu) frames with raw appended binary data, one
// vertex cell per node, and a .pvd collection that indexes them by time. Files are written to
// a temporary name and renamed, so an interrupted run never leaves a half-written frame.
// A distributed run writes one .vtu piece per rank and a .pvtu index of the pieces.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "peridot/output/file.hpp"  // write_atomically

namespace peridot::output {

struct PointArray {
  std::string name;
  int components = 1;
  std::variant<const double*, const std::int32_t*, const std::int64_t*, const std::uint8_t*> data;
};

// points: 3 n doubles.
void write_vtu(const std::filesystem::path& path, std::size_t n, const double* points,
               const std::vector<PointArray>& arrays);

// The .pvtu index (VTK XML PUnstructuredGrid) of pieces written by write_vtu with the same
// arrays: it lists each array's name, type and components (the data pointers are not used),
// Float64 points and one <Piece Source="..."/> per piece, in order (file names relative to the
// .pvtu's folder). Written atomically.
void write_pvtu(const std::filesystem::path& path, const std::vector<PointArray>& arrays,
                const std::vector<std::string>& pieces);

class PvdWriter {
 public:
  explicit PvdWriter(std::filesystem::path path) : path_(std::move(path)) {}
  // Adds a frame (file relative to the .pvd's folder) and rewrites the index.
  void add(double time, const std::string& file);
  const std::vector<std::pair<double, std::string>>& frames() const { return frames_; }
  // A continued run (run/checkpoint.hpp): the frames written before, and the index rewritten.
  void resume(std::vector<std::pair<double, std::string>> frames);

 private:
  void write() const;
  std::filesystem::path path_;
  std::vector<std::pair<double, std::string>> frames_;
};

}  // namespace peridot::output
