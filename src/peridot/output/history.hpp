#pragma once
// Time histories: a CSV file with a header row of named columns and one row per history step,
// each row written whole with one unbuffered write (output/file.hpp), so the file always ends
// with a complete row. Rank 0 writes it; row() is a collective in a distributed run: a write
// that fails ends every rank with the same message (par::agree).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace peridot::output {

class OutFile;

class HistoryWriter {
 public:
  // append: a continued run (run/checkpoint.hpp) adds its rows to the file, whose header and
  // earlier rows are already there (a missing file is started anew).
  HistoryWriter(const std::filesystem::path& path, std::vector<std::string> columns,
                bool append = false);
  ~HistoryWriter();
  void row(const std::vector<double>& values);  // same order as the columns
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  std::unique_ptr<OutFile> out_;
  std::vector<std::string> columns_;
};

}  // namespace peridot::output
