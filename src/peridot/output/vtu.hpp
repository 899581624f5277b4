#pragma once
// ParaView output: VTK XML UnstructuredGrid (.vtu) frames with raw appended binary data, one
// vertex cell per node, and a .pvd collection that indexes them by time. Files are written to
// a temporary name and renamed, so an interrupted run never leaves a half-written frame.
#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

namespace peridot::output {

struct PointArray {
  std::string name;
  int components = 1;
  std::variant<const double*, const std::int32_t*, const std::int64_t*, const std::uint8_t*> data;
};

// points: 3 n doubles.
void write_vtu(const std::filesystem::path& path, std::size_t n, const double* points,
               const std::vector<PointArray>& arrays);

class PvdWriter {
 public:
  explicit PvdWriter(std::filesystem::path path) : path_(std::move(path)) {}
  // Adds a frame (file relative to the .pvd's folder) and rewrites the index.
  void add(double time, const std::string& file);

 private:
  std::filesystem::path path_;
  std::vector<std::pair<double, std::string>> frames_;
};

// Writes text to path via a temporary file and a rename.
void write_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace peridot::output
