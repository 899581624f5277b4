#pragma once
// The numeric CSV files that `peridot run` writes (history.csv, fragments/step_N.csv): a header
// row of column names, then rows of numbers, each with as many values as the header has names.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace peridot::post {

struct NumericCsv {
  std::filesystem::path file;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  // Index of a column; an InputError naming the file when it has no such column.
  std::size_t column(std::string_view name) const;
};

// Reads a whole file; blank lines are skipped. what: the file's role in the messages, e.g.
// "the history.csv that `peridot run` writes". A missing file, a row of the wrong length or a
// cell that is not a number is an InputError naming the file, line and column.
NumericCsv read_numeric_csv(const std::filesystem::path& file, std::string_view what);

}  // namespace peridot::post
