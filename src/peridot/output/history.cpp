#include "peridot/output/history.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "peridot/output/file.hpp"
#include "peridot/output/record.hpp"
#include "peridot/parallel/comm.hpp"

namespace peridot::output {

HistoryWriter::HistoryWriter(const std::filesystem::path& path, std::vector<std::string> columns,
                             bool append)
    : columns_(std::move(columns)) {
  if (!par::is_root()) return;  // rank 0 writes the history of a distributed run
  record(path);
  std::error_code ec;
  if (append && std::filesystem::exists(path, ec)) {
    out_ = std::make_unique<OutFile>(path, OutFile::Mode::Append);
    return;
  }
  out_ = std::make_unique<OutFile>(path, OutFile::Mode::Truncate);
  std::string header;
  for (std::size_t c = 0; c < columns_.size(); ++c) header += (c ? "," : "") + columns_[c];
  out_->write(header + '\n');
}

HistoryWriter::~HistoryWriter() = default;

void HistoryWriter::row(const std::vector<double>& values) {
  std::string error;
  if (par::is_root()) {
    std::string line;
    for (std::size_t c = 0; c < values.size(); ++c)
      line += fmt::format("{}{:.17g}", c ? "," : "", values[c]);
    line += '\n';
    try {
      out_->write(line);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (par::distributed() || !error.empty()) par::agree(error);
}

}  // namespace peridot::output
