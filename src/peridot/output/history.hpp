#pragma once
// Time histories: a CSV file with a header row of named columns and one row per history step.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace peridot::output {

class HistoryWriter {
 public:
  HistoryWriter(const std::filesystem::path& path, std::vector<std::string> columns);
  void row(const std::vector<double>& values);  // same order as the columns
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  std::ofstream out_;
  std::vector<std::string> columns_;
};

}  // namespace peridot::output
