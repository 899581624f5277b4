#pragma once
// HDF5 files (Debian's libhdf5, serial), as checkpoints use them: a file is built in memory
// (the core driver) and written in one go through write_atomically (output/file.hpp), so that
// it is either whole on disk or absent, and a failed write is reported like any output's.
//
// What it holds: attributes of the root group (text, numbers), and 1-D datasets of doubles,
// bytes or 64-bit integers, and texts, at slash-separated paths whose groups are created as
// needed. Datasets are chunked with HDF5's Fletcher-32 checksum, so a corrupted dataset fails
// to read instead of reading as other numbers. h5dump and h5py read the files.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace peridot::output {

class H5Out {
 public:
  H5Out();
  ~H5Out();
  H5Out(const H5Out&) = delete;
  H5Out& operator=(const H5Out&) = delete;

  void attribute(const std::string& name, const std::string& value);
  void attribute(const std::string& name, double value);
  void attribute(const std::string& name, std::int64_t value);
  void dataset(const std::string& path, const std::vector<double>& values);
  void dataset(const std::string& path, const std::vector<std::uint8_t>& values);
  void dataset(const std::string& path, const std::vector<std::int64_t>& values);
  void text(const std::string& path, const std::string& value);
  // Writes the file to path (through path.tmp, fsync and a rename) and records it.
  void save(const std::filesystem::path& path);

 private:
  std::int64_t file_ = -1;  // an hid_t
};

// Reads a file written by H5Out. Every failure throws std::runtime_error naming the file and
// what could not be read.
class H5In {
 public:
  explicit H5In(const std::filesystem::path& path);
  ~H5In();
  H5In(const H5In&) = delete;
  H5In& operator=(const H5In&) = delete;

  const std::filesystem::path& path() const { return path_; }
  bool has(const std::string& path) const;  // a dataset or group
  bool has_attribute(const std::string& name) const;
  std::string text_attribute(const std::string& name) const;
  double number_attribute(const std::string& name) const;
  std::int64_t integer_attribute(const std::string& name) const;
  std::vector<double> doubles(const std::string& path) const;
  std::vector<std::uint8_t> bytes(const std::string& path) const;
  std::vector<std::int64_t> integers(const std::string& path) const;
  std::string text(const std::string& path) const;
  // Every dataset's path (without the leading slash), and what it holds: 'd' doubles,
  // 'b' bytes, 'i' 64-bit integers, 't' a text ('?' anything else).
  std::vector<std::string> datasets() const;
  char kind(const std::string& path) const;

 private:
  std::filesystem::path path_;
  std::int64_t file_ = -1;
};

}  // namespace peridot::output
