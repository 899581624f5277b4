// Where a continued run stands with its outputs: the position a checkpoint keeps, and the
// output folder trimmed to the checkpoint's step (history rows, frames, fragment tables).
#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "peridot/output/file.hpp"
#include "peridot/parallel/comm.hpp"
#include "peridot/run/checkpoint.hpp"
#include "peridot/version.hpp"

namespace peridot {

namespace fs = std::filesystem;

namespace {

// A frame's file: step_N.vtu, step_N.pvtu or step_N_pRRRR.vtu.
bool is_frame_tail(const std::string& rest) {
  if (rest == ".vtu" || rest == ".pvtu") return true;
  return rest.size() == 10 && rest.rfind("_p", 0) == 0 &&
         std::all_of(rest.begin() + 2, rest.begin() + 6,
                     [](char c) { return c >= '0' && c <= '9'; }) &&
         rest.substr(6) == ".vtu";
}

}  // namespace

void save_position(CheckpointOut& ck, const OutputPosition& pos) {
  ck.integer("output/last_frame", pos.last_frame);
  ck.integer("output/history_rows", pos.history_rows);
  std::vector<double> times;
  std::string files;
  for (const auto& [t, f] : pos.frames) {
    times.push_back(t);
    files += f + '\n';
  }
  ck.values("output/frame_times", times);
  ck.text("output/frame_files", files);
  // Every rank has written as many Exodus time steps as there were frames (rank 0's is kept).
  ck.integer("output/exodus_steps", pos.exodus_steps);
}

OutputPosition read_position(const CheckpointIn& ck) {
  OutputPosition pos;
  pos.last_frame = static_cast<long>(ck.integer("output/last_frame"));
  pos.history_rows = static_cast<long>(ck.integer("output/history_rows"));
  const std::vector<double> times = ck.values("output/frame_times");
  const std::vector<std::string> files = split_lines(ck.text("output/frame_files"));
  if (times.size() != files.size())
    throw InputError(fmt::format("checkpoint '{}': its frame list is damaged", ck.path().string()));
  for (std::size_t k = 0; k < times.size(); ++k) pos.frames.emplace_back(times[k], files[k]);
  // A checkpoint of a Peridot before the Exodus output has no count (and no Exodus file).
  if (ck.has("output/exodus_steps"))
    pos.exodus_steps = static_cast<long>(ck.integer("output/exodus_steps"));
  return pos;
}

// ---- the output folder of a continued run ----

namespace {
std::vector<std::pair<double, std::string>> trim_outputs(
    const fs::path& dir, const OutputPosition& pos, long step,
    const std::vector<std::string>& history_columns) {
  // history.csv: the header and the rows up to the checkpoint.
  const fs::path hist = dir / "history.csv";
  std::error_code ec;
  if (fs::exists(hist, ec)) {
    std::ifstream in(hist, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::vector<std::string> lines = split_lines(ss.str());
    std::string header;
    for (std::size_t c = 0; c < history_columns.size(); ++c)
      header += (c ? "," : "") + history_columns[c];
    if (lines.empty() || lines[0] != header)
      throw InputError(fmt::format(
          "'{}' is not this run's history (its columns differ): continue into another output "
          "folder (-o), or move it away",
          hist.string()));
    if (static_cast<long>(lines.size()) - 1 < pos.history_rows)
      throw InputError(fmt::format(
          "'{}' has {} rows; the checkpoint at step {} follows {}: it is not this run's "
          "history",
          hist.string(), lines.size() - 1, step, pos.history_rows));
    std::string kept = header + '\n';
    for (long r = 1; r <= pos.history_rows; ++r) kept += lines[static_cast<std::size_t>(r)] + '\n';
    output::write_atomically(hist, kept);
  }
  // Frames: those the checkpoint lists stay; later ones (and an unlisted one of its step, the
  // frame a stopped run adds) go.
  std::vector<std::string> listed;
  for (const auto& f : pos.frames) listed.push_back(fs::path(f.second).filename().string());
  const fs::path fields = dir / "fields";
  if (fs::is_directory(fields, ec))
    for (const auto& e : fs::directory_iterator(fields, ec)) {
      std::string rest;
      const long s = output::step_in_name(e.path().filename().string(), rest);
      if (s < 0 || !is_frame_tail(rest)) continue;
      const std::string stem = fmt::format("step_{:08}", s);
      const bool is_listed =
          std::find(listed.begin(), listed.end(), stem + ".vtu") != listed.end() ||
          std::find(listed.begin(), listed.end(), stem + ".pvtu") != listed.end();
      if (s > step || (s == step && !is_listed)) fs::remove(e.path(), ec);
    }
  // Fragment tables of later steps.
  if (fs::is_directory(dir / "fragments", ec))
    for (const auto& e : fs::directory_iterator(dir / "fragments", ec)) {
      std::string rest;
      const long s = output::step_in_name(e.path().filename().string(), rest);
      if (s > step && rest == ".csv") fs::remove(e.path(), ec);
    }
  std::vector<std::pair<double, std::string>> keep;
  for (const auto& f : pos.frames)
    if (fs::exists(dir / f.second, ec)) keep.push_back(f);
  return keep;
}

}  // namespace

Continuation begin_continuation(const CheckpointIn& ck, const fs::path& dir, long last_step,
                                const std::vector<std::string>& history_columns,
                                const std::string& step_word, const std::string& time_unit) {
  if (ck.step() > last_step)
    throw InputError(fmt::format("checkpoint '{}' is at {} {}, past this deck's last {} ({})",
                                 ck.path().string(), step_word, ck.step(), step_word, last_step));
  Continuation c;
  c.position = read_position(ck);
  std::string error;
  if (par::is_root()) {
    try {
      c.frames = trim_outputs(dir, c.position, ck.step(), history_columns);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (par::distributed()) par::broadcast(error);
  if (!error.empty()) throw InputError(error);
  c.notes.push_back(fmt::format("continuing from {} at {} {} (t = {:.6g}{})", ck.path().string(),
                                step_word, ck.step(), ck.time(), time_unit));
  if (ck.peridot_version() != kVersion)
    c.notes.push_back(fmt::format("warning: the checkpoint was written by Peridot {}; this is {}",
                                  ck.peridot_version(), kVersion));
  return c;
}

}  // namespace peridot
