#include "peridot/output/history.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "peridot/output/record.hpp"
#include "peridot/parallel/comm.hpp"

namespace peridot::output {

HistoryWriter::HistoryWriter(const std::filesystem::path& path, std::vector<std::string> columns)
    : columns_(std::move(columns)) {
  if (!par::is_root()) return;  // rank 0 writes the history of a distributed run
  record(path);
  out_.open(path, std::ios::trunc);
  if (!out_) throw std::runtime_error(fmt::format("cannot write '{}'", path.string()));
  for (std::size_t c = 0; c < columns_.size(); ++c) out_ << (c ? "," : "") << columns_[c];
  out_ << '\n';
}

void HistoryWriter::row(const std::vector<double>& values) {
  if (!par::is_root()) return;
  std::string line;
  for (std::size_t c = 0; c < values.size(); ++c)
    line += fmt::format("{}{:.17g}", c ? "," : "", values[c]);
  out_ << line << '\n';
  out_.flush();
  if (!out_) throw std::runtime_error("writing the history failed (disk full?)");
}

}  // namespace peridot::output
