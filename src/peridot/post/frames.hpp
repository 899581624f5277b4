#pragma once
// Reader of Peridot's own output: the fields.pvd index (time and file of each frame) and the
// raw-appended .vtu frames that output/vtu.cpp writes (points and any named point array), or
// the .pvtu index of a distributed run's pieces (one .vtu per rank), read as one frame.
// It reads only that layout (UInt64 headers, little endian, raw appended data); anything else,
// a missing file or a truncated one, is an InputError that names the file and what was expected.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace peridot::post {

struct FrameEntry {
  double time = 0;
  std::filesystem::path file;  // the .vtu or .pvtu, resolved against the .pvd's folder
};

// path: an output folder (reads path/fields.pvd) or a .pvd file. Frames in index order.
std::vector<FrameEntry> read_pvd(const std::filesystem::path& path);

enum class ScalarType { Float64, Int32, Int64, UInt8 };
// Its VTK name ("Float64", ...).
const char* scalar_type_name(ScalarType t);

struct PointData {
  std::string name;
  ScalarType type = ScalarType::Float64;
  int components = 1;
  std::vector<unsigned char> bytes;  // num_points × components values, little endian
};

struct Frame {
  std::filesystem::path file;
  std::size_t num_points = 0;
  std::vector<double> points;     // 3 n: the reference positions, interleaved xyz
  std::vector<PointData> arrays;  // in file order

  bool has(std::string_view name) const;
  std::vector<std::string> names() const;
  const PointData& array(std::string_view name) const;  // InputError naming the file if absent
  int components(std::string_view name) const { return array(name).components; }
  // Any array as doubles (num_points × components); integer arrays are converted.
  std::vector<double> doubles(std::string_view name) const;
  // An integer array (Int32, Int64, UInt8) as int64; a Float64 array is an error.
  std::vector<std::int64_t> integers(std::string_view name) const;
};

// Reads a frame: the points and the arrays named in `only` (all when `only` is empty). An
// array named in `only` that the file lacks is an error.
Frame read_vtu(const std::filesystem::path& file, const std::vector<std::string>& only = {});

// The same for a .pvtu: its pieces' points and arrays concatenated in piece order. Every piece
// must have the arrays the index lists (names, types and components); a missing, truncated or
// disagreeing piece is an InputError naming the index and the piece.
Frame read_pvtu(const std::filesystem::path& file, const std::vector<std::string>& only = {});

// A frame listed in fields.pvd: read_pvtu for a .pvtu, read_vtu otherwise.
Frame read_frame(const std::filesystem::path& file, const std::vector<std::string>& only = {});

}  // namespace peridot::post
