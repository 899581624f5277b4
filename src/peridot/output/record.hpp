#pragma once
// What a run owns in its output folder.
//
// The record: every file a run (or `peridot post`) writes into the folder is listed in
// DIR/.peridot-files, one path relative to DIR a line, appended and flushed when the file is
// first written, so that the list survives a run that is killed. The next run into the folder
// removes exactly the files the record lists (and their .tmp), and no file of the user's, even
// one named like Peridot's outputs.
//
// The lock: DIR/.peridot.lock, created exclusively and holding "PID HOST", for as long as a run
// writes into DIR. A second run into the same folder is refused while the first is alive; a
// lock left by a process that no longer runs (killed) is taken over.
#include <cstddef>
#include <filesystem>
#include <string>

namespace peridot::output {

inline constexpr const char* kRecordFile = ".peridot-files";
inline constexpr const char* kLockFile = ".peridot.lock";

// Removes what the record in dir lists (files, their .tmp, and the folders of theirs this
// leaves empty), then the record. Returns the number of files removed; -1 when dir has no record.
long remove_recorded(const std::filesystem::path& dir);

// Records from now on the files written under dir, into dir's record: a fresh record, or
// (append) the existing one. Only one folder is recorded at a time.
void start_recording(const std::filesystem::path& dir, bool append);
void stop_recording();
// Called by the writers for each file they write: recorded (once) when it lies under the
// recorded folder. Throws std::runtime_error when the record cannot be written.
void record(const std::filesystem::path& file);

class FolderLock {
 public:
  // Takes dir's lock, or throws std::runtime_error naming the process that holds it.
  explicit FolderLock(const std::filesystem::path& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  // Set when the lock of a process that no longer runs was taken over: its pid.
  long stale_pid() const { return stale_pid_; }

 private:
  std::filesystem::path path_;
  std::string mine_;
  long stale_pid_ = 0;
};

}  // namespace peridot::output
