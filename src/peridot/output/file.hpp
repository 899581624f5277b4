#pragma once
// The one way output files are written: a POSIX descriptor, every write checked. A failed
// write (a full disk, ENOSPC; a quota; an I/O error) throws std::runtime_error naming the file
// and the system's reason, so a run never ends "complete" with an output it could not write.
//
// Failure injection, for the tests: PERIDOT_FAIL_WRITE_AFTER=N (bytes) makes the write that
// takes this process's output past N bytes fail with ENOSPC, after writing what fits (as a
// full disk does), once: the writes after it succeed again, as when the run removes the
// failed file's temporary and so frees its space. PERIDOT_FAIL_WRITE_RANK=R limits it to rank R
// of a distributed run (default: every rank), and PERIDOT_FAIL_WRITE_PATH=TEXT to the files whose
// path contains TEXT (only their bytes count).
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace peridot::output {

class OutFile {
 public:
  enum class Mode { Truncate, Append };
  // Opens (creates) path; throws naming it when it cannot.
  OutFile(std::filesystem::path path, Mode mode);
  ~OutFile();  // closes, unchecked: call close() to learn of errors
  OutFile(const OutFile&) = delete;
  OutFile& operator=(const OutFile&) = delete;

  void write(const void* data, std::size_t bytes);
  void write(std::string_view s) { write(s.data(), s.size()); }
  // Flushes what was written to the disk (fsync), checked.
  void sync();
  // Closes the descriptor, checked (some file systems report a failed write only here).
  void close();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

// Writes path through path.tmp and a rename: a reader (and a run stopped at any point) sees the
// old file or the new one, never part of one. fill writes the contents to the temporary; on an
// error the temporary is removed and the error rethrown. The record (output/record.hpp) is the
// caller's.
void write_atomically(const std::filesystem::path& path, const std::function<void(OutFile&)>& fill);
// The same for a text, and records path.
void write_atomically(const std::filesystem::path& path, std::string_view text);

// The N of an output file named step_N followed by `rest` (frames step_N.vtu, fragment tables
// step_N.csv, checkpoints step_N.h5), rest set to what follows the digits; -1 when the name
// does not start so, or has more than 18 digits. (No std::regex: GCC 12 warns inside it under
// the sanitizers.)
long step_in_name(const std::string& name, std::string& rest);

}  // namespace peridot::output
