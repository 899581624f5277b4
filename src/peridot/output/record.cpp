#include "peridot/output/record.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "peridot/output/file.hpp"

namespace peridot::output {

namespace fs = std::filesystem;

namespace {

struct Recorder {
  fs::path dir;  // absolute, normal
  std::unique_ptr<OutFile> out;
  std::set<std::string> seen;
};
std::optional<Recorder> g_recorder;

// A record line is a path inside the folder: relative, without '..'.
bool inside(const fs::path& rel) {
  if (rel.empty() || rel.is_absolute()) return false;
  for (const auto& part : rel)
    if (part == "..") return false;
  return true;
}

std::string host_name() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) return "unknown";
  return host;
}

// Whether process pid runs on this machine as peridot (a pid reused by another program counts
// as gone).
bool peridot_alive(long pid) {
  if (pid <= 0) return false;
  if (kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return false;
  std::ifstream comm(fmt::format("/proc/{}/comm", pid));
  std::string name;
  if (comm && std::getline(comm, name)) return name.rfind("peridot", 0) == 0;
  return true;  // no /proc: trust kill()
}

}  // namespace

long remove_recorded(const fs::path& dir) {
  std::ifstream in(dir / kRecordFile);
  if (!in) return -1;
  long removed = 0;
  std::set<fs::path> folders;
  std::error_code ec;
  for (std::string line; std::getline(in, line);) {
    const fs::path rel(line);
    if (!inside(rel)) continue;
    if (fs::remove(dir / rel, ec)) ++removed;
    fs::remove(dir / (line + ".tmp"), ec);
    for (fs::path p = rel.parent_path(); !p.empty(); p = p.parent_path()) folders.insert(p);
  }
  in.close();
  // Deepest first: a folder the record's files leave empty goes too.
  for (auto it = folders.rbegin(); it != folders.rend(); ++it)
    if (fs::is_directory(dir / *it, ec) && fs::is_empty(dir / *it, ec)) fs::remove(dir / *it, ec);
  fs::remove(dir / kRecordFile, ec);
  return removed;
}

void start_recording(const fs::path& dir, bool append) {
  stop_recording();
  Recorder r;
  std::error_code ec;
  r.dir = fs::absolute(dir, ec).lexically_normal();
  const fs::path file = dir / kRecordFile;
  if (append) {
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);) r.seen.insert(line);
  }
  r.out = std::make_unique<OutFile>(file, append ? OutFile::Mode::Append : OutFile::Mode::Truncate);
  g_recorder = std::move(r);
}

void stop_recording() {
  g_recorder.reset();
}

void record(const fs::path& file) {
  if (!g_recorder) return;
  Recorder& r = *g_recorder;
  std::error_code ec;
  const fs::path rel = fs::absolute(file, ec).lexically_normal().lexically_relative(r.dir);
  if (!inside(rel)) return;
  const std::string line = rel.generic_string();
  if (!r.seen.insert(line).second) return;
  r.out->write(line + '\n');  // unbuffered: on disk before the file is written
}

FolderLock::FolderLock(const fs::path& dir) : path_(dir / kLockFile) {
  mine_ = fmt::format("{} {}\n", static_cast<long>(getpid()), host_name());
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd >= 0) {
      const bool ok = write(fd, mine_.data(), mine_.size()) == static_cast<ssize_t>(mine_.size());
      close(fd);
      if (!ok) {
        std::error_code ec;
        fs::remove(path_, ec);
        throw std::runtime_error(fmt::format("cannot write the lock file '{}'", path_.string()));
      }
      return;
    }
    if (errno != EEXIST)
      throw std::runtime_error(fmt::format("cannot create the lock file '{}': {}", path_.string(),
                                           std::strerror(errno)));
    std::ifstream in(path_);
    long pid = 0;
    std::string host;
    in >> pid >> host;
    if (host == host_name() && !peridot_alive(pid)) {
      stale_pid_ = pid;  // its run was killed: the folder is free
      std::error_code ec;
      fs::remove(path_, ec);
      continue;
    }
    throw std::runtime_error(fmt::format(
        "output folder '{}' is in use by peridot process {} on {} (lock file '{}'): wait for "
        "that run to end or give another folder (-o); if no run uses the folder, remove the "
        "lock file",
        dir.string(), pid, host.empty() ? std::string("an unknown host") : host, path_.string()));
  }
  throw std::runtime_error(fmt::format("cannot take the lock file '{}'", path_.string()));
}

FolderLock::~FolderLock() {
  std::ifstream in(path_);
  std::stringstream ss;
  ss << in.rdbuf();
  in.close();
  std::error_code ec;
  if (ss.str() == mine_) fs::remove(path_, ec);
}

}  // namespace peridot::output
