#include "peridot/post/csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <fstream>

#include "peridot/core/error.hpp"

namespace peridot::post {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

std::size_t NumericCsv::column(std::string_view name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end())
    throw InputError(
        fmt::format("{}:1: no column '{}' in the header row", file.string(), std::string(name)));
  return static_cast<std::size_t>(it - header.begin());
}

NumericCsv read_numeric_csv(const std::filesystem::path& file, std::string_view what) {
  NumericCsv csv;
  csv.file = file;
  std::ifstream in(file);
  if (!in)
    throw InputError(
        fmt::format("cannot open '{}': expected {}", file.string(), std::string(what)));
  std::string line;
  if (!std::getline(in, line) || line.empty())
    throw InputError(fmt::format("{}:1: expected a header row of column names", file.string()));
  csv.header = split(line);
  for (int ln = 2; std::getline(in, line); ++ln) {
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != csv.header.size())
      throw InputError(fmt::format("{}:{}: {} values, expected {} (the header's columns)",
                                   file.string(), ln, cells.size(), csv.header.size()));
    std::vector<double> row(cells.size());
    std::size_t col = 1;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string& s = cells[c];
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), row[c]);
      if (ec != std::errc() || end != s.data() + s.size() || s.empty())
        throw InputError(fmt::format("{}:{}:{}: '{}' (column {}) is not a number", file.string(),
                                     ln, col, s, csv.header[c]));
      col += s.size() + 1;
    }
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

}  // namespace peridot::post
