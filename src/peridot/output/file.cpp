#include "peridot/output/file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "peridot/output/record.hpp"
#include "peridot/parallel/comm.hpp"

namespace peridot::output {

namespace {

// The injected failure (file.hpp): the bytes this process may still write before one fails;
// negative when no failure is injected (or it has happened).
long long& injection_budget() {
  static long long budget = [] {
    const char* after = std::getenv("PERIDOT_FAIL_WRITE_AFTER");
    if (!after || !*after) return -1LL;
    const char* rank = std::getenv("PERIDOT_FAIL_WRITE_RANK");
    if (rank && *rank && std::atoi(rank) != par::rank()) return -1LL;
    return std::atoll(after);
  }();
  return budget;
}

// PERIDOT_FAIL_WRITE_PATH: whether the injection counts the writes to this file.
bool injection_applies(const std::filesystem::path& p) {
  static const char* only = std::getenv("PERIDOT_FAIL_WRITE_PATH");
  return !only || !*only || p.string().find(only) != std::string::npos;
}

[[noreturn]] void fail(const std::filesystem::path& p, int err) {
  throw std::runtime_error(fmt::format("writing '{}' failed: {}", p.string(), std::strerror(err)));
}

}  // namespace

OutFile::OutFile(std::filesystem::path path, Mode mode) : path_(std::move(path)) {
  const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (mode == Mode::Append ? O_APPEND : O_TRUNC);
  fd_ = ::open(path_.c_str(), flags, 0644);
  if (fd_ < 0)
    throw std::runtime_error(
        fmt::format("cannot write '{}': {}", path_.string(), std::strerror(errno)));
}

OutFile::~OutFile() {
  if (fd_ >= 0) ::close(fd_);
}

void OutFile::write(const void* data, std::size_t bytes) {
  const char* p = static_cast<const char*>(data);
  long long& budget = injection_budget();
  bool inject = false;
  if (budget >= 0 && !injection_applies(path_)) {
    // Not a file the injection watches.
  } else if (budget >= 0 && static_cast<long long>(bytes) > budget) {
    bytes = static_cast<std::size_t>(budget);  // what fits, then ENOSPC
    budget = -1;
    inject = true;
  } else if (budget >= 0) {
    budget -= static_cast<long long>(bytes);
  }
  while (bytes > 0) {
    const ssize_t w = ::write(fd_, p, bytes);
    if (w < 0) {
      if (errno == EINTR) continue;
      fail(path_, errno);
    }
    p += w;
    bytes -= static_cast<std::size_t>(w);
  }
  if (inject) fail(path_, ENOSPC);
}

void OutFile::sync() {
  if (fd_ >= 0 && ::fsync(fd_) != 0) fail(path_, errno);
}

void OutFile::close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail(path_, errno);
}

void write_atomically(const std::filesystem::path& path, std::string_view text) {
  record(path);
  write_atomically(path, [&](OutFile& out) { out.write(text); });
}

void write_atomically(const std::filesystem::path& path,
                      const std::function<void(OutFile&)>& fill) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  try {
    OutFile out(tmp, OutFile::Mode::Truncate);
    fill(out);
    out.close();
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec)
    throw std::runtime_error(
        fmt::format("renaming '{}' to '{}' failed: {}", tmp.string(), path.string(), ec.message()));
}

long step_in_name(const std::string& name, std::string& rest) {
  if (name.rfind("step_", 0) != 0) return -1;
  std::size_t k = 5;
  while (k < name.size() && name[k] >= '0' && name[k] <= '9') ++k;
  if (k == 5 || k - 5 > 18) return -1;
  rest = name.substr(k);
  return std::stol(name.substr(5, k - 5));
}

}  // namespace peridot::output
